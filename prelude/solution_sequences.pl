%% SWI-Prolog's library(solution_sequences): limit/2, offset/2, call_nth/2,
%% distinct/1,2 and order_by/2, which select, skip, number, deduplicate
%% and order the answers of a goal the way SQL's LIMIT, OFFSET, DISTINCT
%% and ORDER BY do, without collecting them first (except order_by/2).
%
%  The counters live in a term updated with nb_setarg/3, as SWI's own
%  implementation does, so that they survive backtracking into the goal.

%% limit(+Count, :Goal)
%  The first Count answers of Goal (Count may be inf); none for 0.
limit(Count, Goal) :-
    '$seq_count'(Count, limit/2),
    (   Count == inf
    ->  call(Goal)
    ;   Count > 0,
        State = count(0),
        call(Goal),
        arg(1, State, N0),
        N is N0+1,
        (   N =:= Count
        ->  !
        ;   nb_setarg(1, State, N)
        )
    ).

%% offset(+Count, :Goal)
%  The answers of Goal after the first Count.
offset(Count, Goal) :-
    '$seq_count'(Count, offset/2),
    (   Count == inf
    ->  fail
    ;   Count > 0
    ->  State = count(0),
        call(Goal),
        arg(1, State, N0),
        (   N0 >= Count
        ->  true
        ;   N is N0+1,
            nb_setarg(1, State, N),
            fail
        )
    ;   call(Goal)
    ).

'$seq_count'(Count, _) :- Count == inf, !.
'$seq_count'(Count, PI) :-
    (   var(Count)
    ->  throw(error(instantiation_error, PI))
    ;   \+ integer(Count)
    ->  throw(error(type_error(integer, Count), PI))
    ;   Count < 0
    ->  throw(error(domain_error(not_less_than_zero, Count), PI))
    ;   true
    ).

%% call_nth(:Goal, ?Nth)
%  Goal's Nth answer (counting from 1); with Nth unbound, every answer
%  numbered.
call_nth(Goal, Nth) :-
    integer(Nth),
    !,
    (   Nth > 0
    ->  State = count(0),
        call(Goal),
        arg(1, State, N0),
        N is N0+1,
        nb_setarg(1, State, N),
        N =:= Nth,
        !
    ;   throw(error(domain_error(not_less_than_one, Nth), call_nth/2))
    ).
call_nth(Goal, Nth) :-
    var(Nth),
    !,
    State = count(0),
    call(Goal),
    arg(1, State, N0),
    N is N0+1,
    nb_setarg(1, State, N),
    Nth = N.
call_nth(_, Nth) :-
    throw(error(type_error(integer, Nth), call_nth/2)).

%% distinct(:Goal)
%  The answers of Goal, each only the first time it comes (variants are
%  the same answer).
distinct(Goal) :-
    distinct(Goal, Goal).

%% distinct(?Witness, :Goal)
%  The answers of Goal whose Witness was not seen in an earlier answer.
distinct(Witness, Goal) :-
    term_variables(Witness, Vars),
    Key =.. [v|Vars],
    State = seen([]),
    call(Goal),
    arg(1, State, Seen),
    \+ ( member(S, Seen), S =@= Key ),
    nb_setarg(1, State, [Key|Seen]).

%% order_by(+Spec, :Goal)
%  The answers of Goal ordered by Spec, a list of asc(Key) and desc(Key)
%  (standard order of terms, first key first); equal keys keep Goal's
%  order. All answers are collected first.
order_by(Spec, Goal) :-
    must_be(list, Spec),
    (   Spec == []
    ->  throw(error(domain_error(non_empty_list, []), order_by/2))
    ;   true
    ),
    '$order_keys'(Spec, Keys, Dirs),
    term_variables(Goal, GVars),
    Templ =.. [v|GVars],
    append(Keys, [Templ], Row0),
    Row =.. [row|Row0],
    findall(Row, Goal, Rows),
    length(Spec, NK),
    '$order_sort'(NK, Dirs, Rows, Sorted),
    member(Row, Sorted).

'$order_keys'([], [], []).
'$order_keys'([S|Ss], [K|Ks], [D|Ds]) :-
    (   var(S)
    ->  throw(error(instantiation_error, order_by/2))
    ;   S = asc(K)
    ->  D = (@=<)
    ;   S = desc(K)
    ->  D = (@>=)
    ;   throw(error(domain_error(order_specifier, S), order_by/2))
    ),
    '$order_keys'(Ss, Ks, Ds).

% Stable sorts from the last key to the first.
'$order_sort'(0, _, Rows, Rows) :- !.
'$order_sort'(I, Dirs, Rows0, Rows) :-
    nth1(I, Dirs, D),
    sort(I, D, Rows0, Rows1),
    I1 is I-1,
    '$order_sort'(I1, Dirs, Rows1, Rows).
