:- module(helpers, [double/2]).
double(X, Y) :- Y is 2*X.
:- initialization(loaded_once).
loaded_once :- write(helpers_loaded), nl.
