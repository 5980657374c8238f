% reachable/2,3 and reachable_arm/3,4 on the project's PR2 (kb/kitchen.pl):
% the robot turned to face the table (yaw -pi/2) with a cup on the table
% 0.6 m in front of its base, then the robot moved 3 m from the cup.
:- consult('../../kb/kitchen.pl').

% The base centre at (1.2, 0.25), facing -y; the table's near edge is at
% y = -0.2, the cup (radius 0.04) 15 cm in from it, 0.6 m from the base.
:- set_pose(pr2, pose([1.2, 0.25, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476])).
:- spawn_object(mug, cup, pose([1.2, -0.35, 0.8], [0.0, 0.0, 0.0, 1.0])).
% A milk carton on the table beside it, turned by 30 degrees.
:- spawn_object(milk1, milk, pose([1.45, -0.3, 0.85], [0.0, 0.0, 0.258819045, 0.965925826])).

far :- assert_pose(pr2, pose([-1.8, -0.35, 0.0], [0.0, 0.0, 0.0, 1.0])).
