% look_at/2 on the project's PR2 (kb/kitchen.pl): after pointing the head,
% the optical axis (the z axis of wide_stereo_optical_frame) passes through
% the target, checked here by arithmetic on link_pose/3.
:- consult('../../kb/kitchen.pl').

%   aim_error(+Target, -Degrees): the angle between the camera's optical axis
%   and the direction from the camera to Target (a pose, or an object's box
%   centre), to a tenth of a degree.
aim_error(Target, Deg) :-
    link_pose(pr2, wide_stereo_optical_frame, pose([X, Y, Z], [QX, QY, QZ, QW])),
    % The third column of the rotation matrix of the quaternion: the frame's z axis.
    ZX is 2 * (QX * QZ + QW * QY),
    ZY is 2 * (QY * QZ - QW * QX),
    ZZ is 1 - 2 * (QX * QX + QY * QY),
    point(Target, [TX, TY, TZ]),
    DX is TX - X, DY is TY - Y, DZ is TZ - Z,
    N is sqrt(DX * DX + DY * DY + DZ * DZ),
    C is min(1.0, (ZX * DX + ZY * DY + ZZ * DZ) / N),
    Deg is round(acos(C) * 180 / pi * 10) / 10.

point(pose(P, _), P) :- !.
point(O, [X, Y, Z]) :-
    bounding_box(O, box([X0, Y0, Z0], [X1, Y1, Z1])),
    X is (X0 + X1) / 2, Y is (Y0 + Y1) / 2, Z is (Z0 + Z1) / 2.

%   head(-Pan, -Tilt): the head joints, to the milliradian.
head(Pan, Tilt) :-
    joint_state(pr2, head_pan_joint, P), Pan is round(P * 1000) / 1000,
    joint_state(pr2, head_tilt_joint, T), Tilt is round(T * 1000) / 1000.
