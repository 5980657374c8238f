% run_tests/1 on one unit and on one test; all pass.
:- begin_tests(lists).
test(append) :- append([a], [b], [a, b]).
test(member, nondet) :- member(b, [a, b, c]).
test(length, L == 2) :- length([x, y], L).
:- end_tests(lists).
