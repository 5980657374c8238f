% poses_for_reaching/3 and poses_for_seeing/3 on the project's PR2
% (kb/kitchen.pl): every sampled base pose is checked by moving the robot
% there (assert_pose/2, undone afterwards) and asking reachable/2 or
% look_at/2 and visible/2 again; also the sampling band (0.2-0.7 m from the cup to the
% front of the 0.668 m base, i.e. 0.534-1.034 m to its centre) and the yaw
% (facing the cup, give or take 0.15 rad).
:- consult('../../kb/kitchen.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).

% A second cup on the table, and one floating out of reach above the room.
:- spawn_object(mug, cup, pose([1.2, -0.35, 0.8], [0.0, 0.0, 0.0, 1.0])).
:- spawn_object(kite, cup, pose([0.0, 0.0, 2.4], [0.0, 0.0, 0.0, 1.0])).

%   in_band(+Obj, +BasePose): the base pose is in the reaching band around Obj
%   and faces it; in_band_seeing/2 the same for the seeing band (0.3-1.5 m).
in_band(O, P) :-
    in_band(O, P, 0.2, 0.7).

in_band_seeing(O, P) :-
    in_band(O, P, 0.3, 1.5).

in_band(O, P, Lo, Hi) :-
    object_pose(O, OP),
    pose_xyz_yaw(OP, OX, OY, _, _),
    pose_xyz_yaw(P, X, Y, Z, Yaw),
    Z =:= 0.0,
    D is sqrt((OX - X) ** 2 + (OY - Y) ** 2) - 0.334,
    D >= Lo - 1.0e-6, D =< Hi + 1.0e-6,
    Bearing is atan2(OY - Y, OX - X),
    E is abs(atan2(sin(Bearing - Yaw), cos(Bearing - Yaw))),
    E =< 0.15 + 1.0e-6.

%   reaches_from(+Obj, +BasePose): with the base moved there, Obj is reachable
%   and the base box touches nothing.
reaches_from(O, P) :-
    assert_pose(pr2, P),
    reachable(pr2, O),
    \+ contact(link(pr2, base_link), _).

%   sees_from(+Obj, +BasePose): with the base moved there and the head pointed
%   at Obj, Obj is visible (visible/2) and the base box touches nothing.
sees_from(O, P) :-
    assert_pose(pr2, P),
    look_at(pr2, O),
    visible(pr2, O),
    \+ contact(link(pr2, base_link), _).

rounded(pose([X, Y, Z], _), Yaw0, [RX, RY, RZ, RYaw]) :-
    RX is round(X * 1000) / 1000, RY is round(Y * 1000) / 1000,
    RZ is round(Z * 1000) / 1000, RYaw is round(Yaw0 * 1000) / 1000.

%   sampled(+Pred, +Seed, +Obj, -Poses): every answer of Pred for Obj after
%   set_random(seed(Seed)).
sampled(Pred, Seed, O, Ps) :-
    set_random(seed(Seed)),
    findall(P, call(Pred, pr2, O, P), Ps).

%   in_room(+BasePose): the base's footprint lies inside the room, on the floor
%   (kb/models/kitchen.urdf: the floor spans x -2.6..2.6, y -2.1..2.1; the north wall's
%   inner face is y = 2.0, the west wall's x = -2.5); the PR2's base is 0.67 m square, so
%   its centre keeps 0.33 m from the floor's edges.
in_room(P) :-
    pose_xyz_yaw(P, X, Y, _, _),
    X > -2.5, X < 2.6 - 0.33,
    Y > -2.1 + 0.33, Y < 2.0.
