% resolve/2 for location designators (predicates.md section 4) on the
% project's kitchen (kb/kitchen.pl): seeded and lazy; every solution is
% checked again here by putting the object (or the robot) there and asking
% the predicates the designator names; the limits (max_location_samples,
% 30 rejections in a row: counted with a probe whose grasps count how often
% they are asked for); a designator for an object's place, for the
% robot's place, and for the robot's place to reach an object at a place
% it is not yet; the errors.
:- consult('../../kb/kitchen.pl').
:- consult('../../kb/grasps.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).

r(X, R) :- R is round(X * 1000) / 1000.

rounded(P, [X, Y, Z, A]) :-
    pose_xyz_yaw(P, X0, Y0, Z0, A0),
    r(X0, X), r(Y0, Y), r(Z0, Z), r(A0, A).

%   solutions(+Seed, +Designator, -Poses): every solution after set_random(seed(Seed)).
solutions(Seed, D, Ps) :-
    set_random(seed(Seed)),
    findall(P, resolve(D, P), Ps).

%   on_table_reachable(+Pose): the cup put there stands on the table, and some base
%   pose lets the PR2 reach it there (checked with the base moved there).
on_table_reachable(P) :-
    \+ \+ ( detach(cup), assert_pose(cup, P), on(cup, table),
            poses_for_reaching(pr2, cup, B), assert_pose(pr2, B), reachable(pr2, cup) ).

%   reaches_from(+Base): with the PR2 there, the cup is reachable.
reaches_from(B) :-
    \+ \+ ( assert_pose(pr2, B), reachable(pr2, cup) ).

%   sees_and_reaches_from(+Base): with the PR2 there, it reaches the cup and, its head
%   pointed at it, sees it.
sees_and_reaches_from(B) :-
    \+ \+ ( assert_pose(pr2, B), reachable(pr2, cup), look_at(pr2, cup), visible(pr2, cup) ).

%   reaches_at_from(+Place, +Base): with the cup at Place and the PR2 at Base, the cup
%   is reachable.
reaches_at_from(L, B) :-
    \+ \+ ( assert_pose(cup, L), assert_pose(pr2, B), reachable(pr2, cup) ).

table_place(pose([1.2, -0.5, 0.8005], [0.0, 0.0, 0.0, 1.0])).

%   A probe: an object whose type's grasps count how often they are asked for, so
%   that the number of candidates resolve/2 tests (each reachable_for test asks
%   poses_for_reaching/3, which asks for the grasps once) can be seen. It has no
%   grasp, so every candidate is rejected.
:- multifile(grasp/4).
:- dynamic(probed/1).
grasp(probe, _, _, _) :-
    (   retract(probed(N0))
    ->  N is N0 + 1
    ;   N = 1
    ),
    assertz(probed(N)),
    fail.
:- spawn(probe1, probe, cylinder(0.03, 0.05), pose([2.0, 1.5, 0.025], [0, 0, 0, 1])).

%   tested(+MaxSamples, -N): how many candidates a designator that rejects every
%   candidate tests before it gives up.
tested(Max, N) :-
    retractall(probed(_)),
    set_physics_flag(max_location_samples, Max),
    \+ resolve(a(location, [on(table), for(probe1), reachable_for(pr2)]), _),
    set_physics_flag(max_location_samples, 50),
    (   probed(N)
    ->  true
    ;   N = 0
    ).
