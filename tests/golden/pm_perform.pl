% perform/1 and the process modules outside a projection (they act on the
% current world and record nothing): the project's kitchen and PR2
% (kb/kitchen.pl, kb/grasps.pl). Each action is checked by what changed in
% the world: the base pose after navigation, the head after look_at, the
% cup attached and carried after a grasp and a lift, the cup released at
% the put-down location, the drawer's and the door's joints after open and
% close; every change is undone on backtracking. Then the KB's projection settings,
% the events each action emits inside a projection (an infeasible grasp emits none)
% and the errors.
:- dynamic(projection_setting/2).
:- consult('../../kb/kitchen.pl').
:- consult('../../kb/grasps.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).

r(X, R) :- R is round(X * 1000) / 1000.

%   xyz_yaw(+Obj, -[X, Y, Z, Yaw]): Obj's pose, rounded to the millimetre.
xyz_yaw(O, [X, Y, Z, A]) :-
    object_pose(O, P),
    pose_xyz_yaw(P, X0, Y0, Z0, A0),
    r(X0, X), r(Y0, Y), r(Z0, Z), r(A0, A).

%   A base pose from which the PR2 reaches the cup (seeded).
stand_for_cup(P) :-
    set_random(seed(1)),
    once(poses_for_reaching(pr2, cup, P)).

nav(P) :- perform(an(action, [type(navigation), goal(P)])).
act(Verb, O) :- perform(an(action, [to(Verb), obj(O)])).

%   picked(-Arm): drive to the cup, look at it, perceive it, grasp it, lift
%   it; Arm is the arm that holds it.
picked :-
    stand_for_cup(P),
    nav(P),
    act(look_at, cup),
    act(perceive, cup),
    act(grasp, cup),
    act(lift, cup).

%   The put-down location: 5 cm to the left of where the cup stood, on the counter.
put_down_pose(pose([-1.25, 1.62, 0.9305], [0.0, 0.0, 0.0, 1.0])).

%   events(+Goal): project Goal (seed 1) and print its events, times rounded, the
%   action designators shown by their verb.
events(G) :-
    project(G, [seed(1)], TL),
    timeline_events(TL, Es),
    forall(member(T-E, Es), ( T1 is round(T * 1000) / 1000, short(E, S), writeq(T1-S), nl )).

short(action_started(M, an(action, Ps)), started(M, V)) :- !, verb(Ps, V).
short(action_finished(M, an(action, Ps)), finished(M, V)) :- !, verb(Ps, V).
short(E, E).

verb(Ps, V) :- ( memberchk(to(V), Ps) -> true ; memberchk(type(V), Ps) ).
