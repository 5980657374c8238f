%% SWI-Prolog's library(statistics) timing: time/1 prints what a goal cost
%% as SWI prints it; call_time/2,3 return it.
%
%  envision has no dicts, so call_time/2,3's Time is the list
%  [cpu-Seconds, inferences-Count, wall-Seconds] (SWI-Prolog's dict
%  time{cpu:..., inferences:..., wall:...} as pairs).

%% time(:Goal)
%  Call Goal and print, on standard error, the inferences, CPU time and
%  wall time it took (after each answer, and on failure or an error).
time(Goal) :-
    '$time_state'(S0),
    '$cp_height'(H0),
    (   catch(Goal, E, ('$time_report'(S0), throw(E))),
        '$cp_height'(H1),
        '$time_report'(S0),
        (   H1 =:= H0+1
        ->  !
        ;   true
        )
    ;   '$time_report'(S0),
        fail
    ).

%% call_time(:Goal, -Time)
%  Call Goal; Time is [cpu-Seconds, inferences-Count, wall-Seconds] for
%  the answer found.
call_time(Goal, Time) :-
    call_time(Goal, Time, Result),
    call(Result).

%% call_time(:Goal, -Time, -Result)
%  As call_time/2, Result being true, false or throw(E) for what Goal did.
call_time(Goal, Time, Result) :-
    '$time_state'(S0),
    '$cp_height'(H0),
    (   catch(Goal, E, true),
        '$cp_height'(H1),
        '$time_used'(S0, Time),
        (   var(E)
        ->  Result = true,
            (   H1 =:= H0+1
            ->  !
            ;   true
            )
        ;   !,
            Result = throw(E)
        )
    ;   '$time_used'(S0, Time),
        Result = false
    ).

'$time_state'(t(Wall, Cpu, Inf)) :-
    get_time(Wall),
    statistics(cputime, Cpu),
    statistics(inferences, Inf).

'$time_used'(t(W0, C0, I0), [cpu-C, inferences-I, wall-W]) :-
    '$time_state'(t(W1, C1, I1)),
    C is C1-C0,
    I is max(0, I1-I0-4),
    W is W1-W0.

'$time_report'(S0) :-
    '$time_used'(S0, [cpu-C, inferences-I, wall-W]),
    '$time_message'(I, C, W).

%% '$time_message'(+Inferences, +Cpu, +Wall)
%  SWI-Prolog's line: "% 1,000 inferences, 0.001 CPU in 0.001 seconds
%  (95% CPU, 1000000 Lips)".
'$time_message'(I, C, W) :-
    (   C =:= 0
    ->  Lips = 'Infinite'
    ;   Lips is integer(I/C)
    ),
    (   W > 0
    ->  Perc is round(100*C/W)
    ;   Perc = ?
    ),
    format(user_error, "% ~D inferences, ~3f CPU in ~3f seconds (~w% CPU, ~w Lips)~n",
           [I, C, W, Perc, Lips]).
