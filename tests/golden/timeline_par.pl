% par/1 in projection time: a branch moves the plate in steps while another
% watches it; what the watcher sees at each of its clock times is what the
% mover did before that time.
:- spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]), [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1])).
:- spawn(plate, plate, cylinder(0.1, 0.02), pose([0.3, 0, 0.76], [0, 0, 0, 1])).

move(O, X, D) :-
    with_task(move(O, X),
      ( object_pose(O, pose([_, Y, Z], Q)),
        assert_pose(O, pose([X, Y, Z], Q)),
        '$emit_event'(moved(O, X)),
        '$advance_clock'(D) )).

% What the cup branch sees of the plate at each of its steps.
watch(Seen) :-
    with_task(watch,
      ( '$advance_clock'(1.0), object_pose(plate, pose([A|_], _)),
        '$advance_clock'(2.0), object_pose(plate, pose([B|_], _)),
        Seen = [A, B] )).

plates :- move(plate, 0.4, 1.5), move(plate, 0.5, 1.0), move(plate, 0.6, 1.0).

tasks(TL, Ts) :-
    findall(G-P-St-S-E,
            ( task_goal(K, G0, TL), short(G0, G),
              ( subtask(P0, K, TL) -> task_goal(P0, P1, TL), short(P1, P) ; P = none ),
              task_status(K, St, TL), task_start(K, S, TL), task_end(K, E, TL) ),
            Ts).

% Task goals without the plan inside top_level/1, for short answers.
short(top_level(_), top_level) :- !.
short(G, G).
