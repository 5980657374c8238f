%% System predicates written in Prolog over the natives of
%% interpreter/src/library/system.rs and database.rs.

:- '$system_init'.

%% source_file(?File)
%  File (an absolute name) was loaded.
source_file(File) :-
    '$loaded_files'(Fs),
    (   atom(File)
    ->  memberchk(File, Fs)
    ;   member(File, Fs)
    ).

%% source_file(?Head, ?File)
%  The predicate of Head was loaded from File (the last file that defined
%  it).
source_file(Head, File) :-
    '$pred_files'(Ps),
    member(Head-File, Ps).

%% tmp_file_stream(?Encoding, -File, -Stream)
%  A fresh temporary file, created and open for writing as Stream. Also
%  SWI's tmp_file_stream(-File, -Stream, +Options) with extension(Ext).
tmp_file_stream(A, B, C) :-
    (   var(A), is_list(C)
    ->  File = A,
        Stream = B,
        (   memberchk(extension(Ext), C)
        ->  true
        ;   Ext = ''
        )
    ;   File = B,
        Stream = C,
        Ext = ''
    ),
    tmp_file(tmp, Base),
    file_name_extension(Base, Ext, File),
    open(File, write, Stream).

%% gensym(+Base, -Unique)
%  Unique is Base followed by the next number for Base (a1, a2, ...).
gensym(Base, Atom) :-
    atom_concat('$gensym_', Base, Key),
    (   nb_current(Key, N0)
    ->  true
    ;   N0 = 0
    ),
    N is N0+1,
    nb_setval(Key, N),
    atom_concat(Base, N, Atom).

%% reset_gensym(+Base)
%  Count Base's symbols from 1 again.
reset_gensym(Base) :-
    atom_concat('$gensym_', Base, Key),
    nb_setval(Key, 0).
