% initialization(main, main): main runs after loading, and its halt/1
% status is the process's; the toplevel never starts.
:- initialization(main, main).
main :- write(hello), nl, halt(4).
