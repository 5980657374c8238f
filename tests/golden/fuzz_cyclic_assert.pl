% Found by the run_program fuzz target: asserting a cyclic term (here made
% by term_variables/2 without the occurs check: X = [X]) did not end, the
% clause compiler copying the term until memory ran out (2.4 GB). A cyclic
% clause is now a representation error, as in SWI-Prolog.
:- dynamic(d/1).
main :-
    term_variables(X, X),
    assertz(d(X)),
    p(0).
p(_).
cyclic_body :- B = (true, B), assertz((d(1) :- B)).
