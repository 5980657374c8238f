% One camera per robot: look_at/2 points the frame that visible/2 and
% render_png/2 see from, whichever of camera_link/2 and robot_camera/3 the
% KB sets (kb/grasps.pl sets robot_camera(pr2, torso_lift_link,
% wide_stereo_optical_frame)).
:- consult('../../kb/kitchen.pl').
:- set_physics_flag(renderer, cpu).
:- dynamic camera_link/2.

%   aim_error(+Link, +Obj, -Degrees): the angle between Link's z axis (an
%   optical axis) and the direction from Link to the centre of Obj's box,
%   to a tenth of a degree.
aim_error(Link, Obj, Deg) :-
    link_pose(pr2, Link, pose([X, Y, Z], [QX, QY, QZ, QW])),
    ZX is 2 * (QX * QZ + QW * QY),
    ZY is 2 * (QY * QZ - QW * QX),
    ZZ is 1 - 2 * (QX * QX + QY * QY),
    bounding_box(Obj, box([X0, Y0, Z0], [X1, Y1, Z1])),
    DX is (X0 + X1) / 2 - X, DY is (Y0 + Y1) / 2 - Y, DZ is (Z0 + Z1) / 2 - Z,
    N is sqrt(DX * DX + DY * DY + DZ * DZ),
    C is min(1.0, (ZX * DX + ZY * DY + ZZ * DZ) / N),
    Deg is round(acos(C) * 180 / pi * 10) / 10.
