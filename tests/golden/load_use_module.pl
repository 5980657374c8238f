% use_module/1,2 of the user's own file loads it (once); a library envision
% has built in is accepted; any other library is an existence error.
:- use_module(load_modules/helpers).
:- use_module(load_modules/helpers, [double/2]).
:- use_module(library(lists)).
:- use_module(library(apply), [maplist/3]).
:- ensure_loaded(library(solution_sequences)).
:- use_module(library(no_such_library)).
:- use_module(library(dcg/basics)).
