%% Term library predicates written in Prolog: predsort/3 (as SWI-Prolog's
%% library(sort), a top-down merge sort that calls the ordering predicate).

%% predsort(:Compare, +List, -Sorted)
%  Sort List with call(Compare, Delta, A, B) giving Delta one of <, > or =;
%  elements found = to one already kept are dropped (the first is kept).
predsort(P, L, Sorted) :-
    '$predsort_length'(L, N),
    '$predsort'(P, N, L, _, Sorted1),
    Sorted = Sorted1.

'$predsort'(P, 2, [X1,X2|L], L, R) :-
    !,
    call(P, Delta, X1, X2),
    '$predsort2'(Delta, X1, X2, R).
'$predsort'(_, 1, [X|L], L, [X]) :- !.
'$predsort'(_, 0, L, L, []) :- !.
'$predsort'(P, N, L1, L3, R) :-
    '$predsort_halve'(N, N1, N2),
    '$predsort'(P, N1, L1, L2, R1),
    '$predsort'(P, N2, L2, L3, R2),
    '$predmerge'(P, R1, R2, R).

'$predsort2'(<, X1, X2, [X1,X2]).
'$predsort2'(=, X1, _, [X1]).
'$predsort2'(>, X1, X2, [X2,X1]).

'$predmerge'(_, [], R, R) :- !.
'$predmerge'(_, R, [], R) :- !.
'$predmerge'(P, [H1|T1], [H2|T2], Result) :-
    call(P, Delta, H1, H2),
    !,
    '$predmerge_'(Delta, P, H1, H2, T1, T2, Result).

'$predmerge_'(>, P, H1, H2, T1, T2, [H2|R]) :-
    '$predmerge'(P, [H1|T1], T2, R).
'$predmerge_'(=, P, H1, _, T1, T2, [H1|R]) :-
    '$predmerge'(P, T1, T2, R).
'$predmerge_'(<, P, H1, H2, T1, T2, [H1|R]) :-
    '$predmerge'(P, T1, [H2|T2], R).

%% sub_term(?Sub, +Term)
%  Sub is Term or one of its subterms, on backtracking (SWI's
%  library(occurs); Term first, then its arguments left to right).
sub_term(X, X).
sub_term(X, Term) :-
    compound(Term),
    '$sub_term_args'(X, Term).

'$sub_term_args'(X, Term) :-
    Term =.. [_|Args],
    member(A, Args),
    sub_term(X, A).

%% occurrences_of_term(@Sub, @Term, ?Count)
%  Count is the number of subterms of Term that unify with Sub.
occurrences_of_term(Sub, Term, Count) :-
    aggregate_all(count, ( sub_term(S, Term), \+ \+ S = Sub ), Count).

%% contains_term(+Sub, +Term)
%  Some subterm of Term unifies with Sub (the first one is bound).
contains_term(X, Term) :-
    sub_term(X, Term),
    !.

%% contains_var(+Var, +Term)
%  Var (a variable) occurs in Term.
contains_var(V, Term) :-
    sub_term(S, Term),
    S == V,
    !.

%% free_of_term(+Sub, +Term)
%  No subterm of Term unifies with Sub.
free_of_term(Sub, Term) :-
    \+ contains_term(Sub, Term).

%% free_of_var(+Var, +Term)
%  Var does not occur in Term.
free_of_var(V, Term) :-
    \+ contains_var(V, Term).

%% sub_var(+Var, +Term)
%  Var occurs in Term, once for every occurrence.
sub_var(V, Term) :-
    sub_term(S, Term),
    S == V.

%% occurrences_of_var(@Var, @Term, ?Count)
%  Count is the number of times the variable Var occurs in Term.
occurrences_of_var(V, Term, Count) :-
    aggregate_all(count, ( sub_term(S, Term), S == V ), Count).

%% =@=(@A, @B)
%  A and B are variants: equal up to a consistent renaming of their
%  variables (f(X, Y) =@= f(Y, X), but not f(X, X) =@= f(X, Y)).
A =@= B :-
    \+ \+ '$variant'(A, B).

'$variant'(A, B) :-
    copy_term(A, A1),
    copy_term(B, B1),
    numbervars(A1, 0, N),
    numbervars(B1, 0, N),
    A1 == B1.

%% \=@=(@A, @B)
%  A and B are not variants.
A \=@= B :-
    \+ A =@= B.
