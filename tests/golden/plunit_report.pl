% plunit: a unit whose tests use SWI's options, some failing on purpose;
% `envision -g run_tests -t halt` reports each failure and exits 1.
:- use_module(library(plunit)).

:- begin_tests(arith).

test(add) :- X is 1+2, X =:= 3.
test(cond, X == 3) :- X is 1+2.
test(cond_true, true(X =:= 4)) :- X is 2*2.
test(fails, fail) :- 1 > 2.
test(throws, throws(error(type_error(_, _), _))) :- atom_length(1+2, _).
test(error, error(instantiation_error)) :- atom_length(_, _).
test(all, all(X == [1, 2, 3])) :- member(X, [1, 2, 3]).
test(set, set(X == [a, b])) :- member(X, [b, a, b]).
test(nondet, [nondet]) :- member(_, [1, 2]).
test(setup, [setup(assertz(tmp_fact(1))), cleanup(retractall(tmp_fact(_))), true(X == 1)]) :- tmp_fact(X).
test(forall, [forall(member(X, [1, 2, 3])), true(Y > X)]) :- Y is X + 1.
test(blocked, blocked(not_ready)) :- fail.

:- dynamic(tmp_fact/1).

:- end_tests(arith).

:- begin_tests(broken).

test(wrong, X == 4) :- X is 1+2.
test(fails) :- 1 > 2.
test(succeeds, fail) :- true.
test(raises) :- atom_length(_, _).
test(wrong_error, throws(foo)) :- throw(bar).
test(wrong_all, all(X == [1, 2])) :- member(X, [1, 2, 3]).
test(choicepoint) :- member(_, [1, 2]).

:- end_tests(broken).
