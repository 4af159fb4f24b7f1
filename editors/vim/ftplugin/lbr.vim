" Vim filetype plugin for lbr, the modeling language of lbrm (a Modelica 3.6 subset).
if exists('b:did_ftplugin')
  finish
endif
let b:did_ftplugin = 1

" comments as in C++; the house style of stdlib/ indents by two spaces
setlocal commentstring=//\ %s
setlocal comments=s1:/*,mb:*,ex:*/,://
setlocal formatoptions-=t formatoptions+=croql
setlocal shiftwidth=2 softtabstop=2 expandtab
setlocal suffixesadd=.lbr

let b:undo_ftplugin = 'setlocal commentstring< comments< formatoptions< shiftwidth< softtabstop<'
      \ . ' expandtab< suffixesadd<'
