:- initialization(main, main).
main :- '$panic'(boom).
