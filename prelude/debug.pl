%% SWI-Prolog's library(debug): assertion/1, and debug/3 messages printed
%% only for the topics switched on with debug/1.

:- dynamic('$debugging'/1).

%% assertion(:Goal)
%  Goal must succeed (once); if it fails or raises, print the goal and
%  raise assertion_failed, as SWI-Prolog does.
assertion(G) :-
    (   catch(once(G), E, true)
    ->  (   var(E)
        ->  true
        ;   '$assertion_failed'(G)
        )
    ;   '$assertion_failed'(G)
    ).

'$assertion_failed'(G) :-
    format(user_error, "goal unexpectedly failed: ~q~n", [G]),
    throw(error(assertion_failed(G), _)).

%% debug(+Topic)
%  Print the debug/3 messages of Topic from now on.
debug(Topic) :-
    (   '$debugging'(Topic)
    ->  true
    ;   assertz('$debugging'(Topic))
    ).

%% nodebug(+Topic)
%  Stop printing the debug/3 messages of Topic (of every topic for _).
nodebug(Topic) :-
    retractall('$debugging'(Topic)).

%% debugging(?Topic)
%  Topic's debug/3 messages are printed.
debugging(Topic) :-
    '$debugging'(Topic).

%% debug(+Topic, +Format, +Args)
%  format(Format, Args) on standard error, as a `% ` comment line, when
%  Topic is switched on by debug/1; nothing otherwise.
debug(Topic, Format, Args) :-
    (   '$debugging'(T), T = Topic
    ->  format(user_error, "% ", []),
        format(user_error, Format, Args),
        nl(user_error)
    ;   true
    ).
