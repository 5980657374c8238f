% What a program grows off its stacks counts against the stack_limit flag
% too: the strings on its heap, the atom table (atoms are never freed: all
% the atoms of the process, against the flag of the engine that makes a
% new one) and the clauses programs assert (all of the process's, while
% they live). Past the limit each is resource_error(memory), where the
% process used to grow until it was killed.
%
% quote/1 (found by the run_program fuzz target): each level quotes its
% argument into an atom, about doubling it.
quote(X) :- term_to_atom(X, Y), quote(Y).
% gensym/1: a new small atom each step.
gensym(N) :- atom_concat(name_, N, A), atom_length(A, _), N1 is N + 1, gensym(N1).
% keep/3: a megabyte string copied N times and kept in a list (few cells,
% much text).
big(S, S) :- string_length(S, N), N >= 1048576, !.
big(S, B) :- string_concat(S, S, S2), big(S2, B).
keep(_, 0, []) :- !.
keep(S, N, [T|Ts]) :- string_concat(S, "x", T), N1 is N - 1, keep(S, N1, Ts).
% grow/1: a thousand-element list asserted again and again.
:- dynamic(fact/1).
grow(N) :- length(L, 1000), assertz(fact(L)), N1 is N + 1, grow(N1).
% A counter kept by retract and assert runs in constant memory.
:- dynamic(counter/1).
count(0) :- !.
count(N) :- retract(counter(K)), K1 is K + 1, assertz(counter(K1)), N1 is N - 1, count(N1).
