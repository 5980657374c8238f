% A world without a floor (as the IAI kitchen and most PyBullet scenes):
% the PR2, a table and a cup on it, nothing under the robot. Base poses for
% reaching are still sampled (the ground check applies only where the world
% models ground under the robot), and each passes reachable/2 again.
:- consult('../../kb/grasps.pl').
:- load_urdf('../../kb/models/pr2.urdf', pr2, pose([0, -2, 0], [0, 0, 0, 1])).
:- spawn(table, table, box(0.8, 1.2, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]),
         [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([-0.2, 0.1, 0.8005], [0, 0, 0, 1])).

reaches_from(P) :-
    object_pose(pr2, P0),
    set_pose(pr2, P),
    (   reachable(pr2, cup)
    ->  set_pose(pr2, P0)
    ;   set_pose(pr2, P0),
        fail
    ).
