% blocking/3,4 on the project's PR2 (kb/kitchen.pl): the robot facing the
% table with a cup 0.6 m in front of its base, then a box put between the
% gripper and the cup.
:- consult('../../kb/kitchen.pl').

:- set_pose(pr2, pose([1.2, 0.25, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476])).
:- spawn_object(mug, cup, pose([1.2, -0.35, 0.8], [0.0, 0.0, 0.0, 1.0])).
% The scene's plate, moved to the far end of the table: where it stands in
% kitchen.pl, 0.2 m to the robot's right of the mug, the forearm passes over
% it in the left arm's right-side pre-grasp and grazes it.
:- set_pose(plate, pose([1.6, -0.75, 0.76], [0.0, 0.0, 0.0, 1.0])).

% with(+Spawns, :Goal): Goal with the boxes of Spawns in the world, which are
% removed again afterwards, whether Goal succeeds, fails or raises.
with(Spawns, G) :-
    maplist(put, Spawns),
    catch(G, E, true),
    !,
    maplist(take, Spawns),
    (   nonvar(E) -> throw(E) ; true ).
with(Spawns, _) :-
    maplist(take, Spawns),
    fail.

put(N-box(X, Y, Z, SX, SY, SZ)) :- spawn(N, box, box(SX, SY, SZ), pose([X, Y, Z], [0, 0, 0, 1])).
take(N-_) :- remove(N).

% A box standing on the table between the robot and the mug, 4 cm in front
% of the mug's near side: where the palm goes in the front grasp.
crate(crate-box(1.2, -0.25, 0.8, 0.06, 0.03, 0.1)).
% A second one beside it, and a stool behind the robot.
crate2(crate2-box(1.28, -0.25, 0.8, 0.06, 0.03, 0.1)).
stool(stool-box(1.2, 1.2, 0.15, 0.3, 0.3, 0.3)).
