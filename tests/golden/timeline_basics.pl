% A tiny plan made of the recording primitives, for the timeline goldens:
% a cup moved along a table in steps, each step a task that emits an
% event and advances the projection clock.
:- spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]),
         [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1])).

step(X) :-
    with_task(move(cup, X),
              ( assert_pose(cup, pose([X, 0, 0.8], [0, 0, 0, 1])),
                '$emit_event'(object_moved(cup, X)),
                '$advance_clock'(1.5) )).

plan :-
    with_task(slide(cup),
              ( step(0.1), step(0.2), step(0.3) )).

failing_plan :-
    with_task(slide(cup), ( step(0.1), with_task(check, fail) )).

raising_plan :-
    with_task(slide(cup), ( step(0.1), X is foo + 1, step(X) )).

% Events that change nothing (a look) store the same world as the event
% before them; during/2 asks such a run of worlds once.
quiet_plan :-
    step(0.1),
    '$emit_event'(looked),
    '$emit_event'(looked_again),
    '$advance_clock'(1),
    step(0.2).
