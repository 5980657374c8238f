% Worlds as managed values: copies are copy-on-write, reclaimed when
% backtracking makes them unreachable, kept while an escaped handle can
% reach them (builtins/WORLD.md, "Worlds and state").
:- spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]),
         [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0.1, 0.1, 0.8005], [0, 0, 0, 1])).

% A world made in a directive is reclaimed when the directive ends; one
% kept in a global variable lives on.
:- world_copy(_, W), nb_setval(scene_copy, W),
   with_world(W, set_pose(cup, pose([0.3, 0.1, 0.8005], [0, 0, 0, 1]))).
:- world_copy(_, _).

cup_x(W, X) :- with_world(W, object_pose(cup, pose([X, _, _], _))).
