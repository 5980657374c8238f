% Text written to a memory stream (with_output_to/2, format/3 to an atom or
% a string) counts against the stack_limit flag. Found by the run_program
% fuzz target: p/1 writes its argument into a string and recurses on the
% string, doubling it each level; it used to end with the process killed
% for memory (a 1 GB allocation), and is now resource_error(memory), as in
% SWI-Prolog.
p(Y) :- with_output_to(string(X), writeq(Y)), p(X).
grow(A) :- format(atom(B), "~w~w", [A, A]), grow(B).
% A term of 2^40 leaves in a few cells: the writer stops once its text
% is past what is left of the limit, instead of writing it whole first.
big(T) :- length(L, 40), foldl([_, T0, f(T0, T0)]>>true, L, a, T).
