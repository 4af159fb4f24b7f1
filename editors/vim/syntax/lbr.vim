" Vim syntax file for lbr, the modeling language of lbrm: a subset of Modelica 3.6 (lexical
" structure after Modelica 3.6 appendix A.1 and lang/syntax/lexer.cpp). Class names are
" highlighted after `model`, `block`, ... and after `end`. Folding: `setlocal foldmethod=syntax`
" folds each long class definition, `model Name` .. `end Name;`.
" tests/editors/vim_syntax.vim checks the groups on tests/editors/sample.lbr.
if exists('b:current_syntax')
  finish
endif
let s:cpo_save = &cpo
set cpo&vim

syn case match

" Keywords (keywords win over matches and regions starting at the same character)
" (the kinds that are followed by a class name are matches, not keywords: a keyword would win
" over the fold region below where both start, at a class at the start of a line)
syn match lbrStructure "\<\%(model\|block\|connector\|record\|package\|function\|type\|class\)\>"
      \ nextgroup=lbrClassName,lbrClassExtends skipwhite
syn keyword lbrStructure operator enumeration
syn keyword lbrStorageClass partial final encapsulated replaceable redeclare each inner outer
      \ parameter constant discrete input output flow stream public protected impure pure
      \ expandable
syn keyword lbrKeyword equation algorithm annotation connect constrainedby extends external
      \ import within
syn keyword lbrKeyword end nextgroup=lbrEndName skipwhite
syn keyword lbrConditional if then else elseif when elsewhen
syn keyword lbrRepeat for while loop in
syn keyword lbrStatement break return
syn keyword lbrOperator and or not
syn keyword lbrBoolean true false
syn keyword lbrType Real Integer Boolean String StateSelect AssertionLevel
syn keyword lbrBuiltin der
syn keyword lbrTime time
" `initial` opens a section (`initial equation`) or is the operator `initial()`
syn match lbrKeyword "\<initial\>"
syn match lbrBuiltin "\<initial\ze\s*("

" The name of a class: after the class kind (also `model extends Name`) and after `end`
syn match lbrClassExtends "\<extends\>" contained nextgroup=lbrClassName skipwhite
syn match lbrClassName "\<\%(extends\>\)\@!\h\w*" contained
syn match lbrClassName "'\%([^'\\]\|\\.\)*'" contained
syn match lbrEndName "\<\%(\%(if\|for\|when\|while\)\>\)\@!\h\w*" contained

" Built-in operators and functions, only as calls: min, max, ... are also attribute names
syn match lbrBuiltin "\<\%(pre\|edge\|change\|terminal\|sample\|noEvent\|smooth\|reinit\|assert\|terminate\|delay\|homotopy\|gradient\|jacobian\|semiLinear\|cardinality\|getInstanceName\)\ze\s*("
syn match lbrBuiltin "\<\%(abs\|sign\|sqrt\|div\|mod\|rem\|ceil\|floor\|integer\|sin\|cos\|tan\|asin\|acos\|atan\|atan2\|sinh\|cosh\|tanh\|exp\|log\|log10\)\ze\s*("
syn match lbrBuiltin "\<\%(ndims\|size\|scalar\|vector\|matrix\|array\|identity\|diagonal\|zeros\|ones\|fill\|linspace\|min\|max\|sum\|product\|transpose\|outerProduct\|symmetric\|cross\|skew\|cat\)\ze\s*("
syn match lbrBuiltin "\<Connections\.\%(root\|potentialRoot\|uniqueRoot\|uniqueRootIndices\|branch\|isRoot\|rooted\)\>"

" Numbers: `1.*x` is 1 .* x, not 1. * x
syn match lbrNumber "\<\d\+\%(\.\%([*/^+-]\)\@!\d*\)\=\%([eE][+-]\=\d\+\)\="

" Quoted identifiers end on their line
syn match lbrQuotedIdent "'\%([^'\\]\|\\.\)*'"

" Strings may span lines; the escapes of Modelica 3.6 section 2.4.6
syn region lbrString start=+"+ skip=+\\\\\|\\"+ end=+"+ contains=lbrEscape,lbrEscapeError,@Spell
syn match lbrEscapeError "\\." contained
syn match lbrEscape "\\['"?\\abfnrtv]" contained

" Comments (defined last: at the same character they win over the operators they start with);
" block comments do not nest
syn keyword lbrTodo TODO FIXME XXX NOTE contained
syn match lbrComment "//.*$" contains=lbrTodo,@Spell
syn region lbrComment start="/\*" end="\*/" contains=lbrTodo,@Spell
syn match lbrCommentError "\*/"

" Folding: a long class definition (not `type Angle = Real(...)`) up to its `end Name;`
syn region lbrClassFold transparent fold keepend
      \ start="^\s*\%(\%(partial\|final\|encapsulated\|replaceable\|redeclare\|inner\|outer\|expandable\|impure\|pure\)\s\+\)*\%(model\|block\|connector\|record\|package\|function\|type\|class\|operator\%(\s\+\%(record\|function\)\)\=\)\s\+\%(extends\s\+\)\=\z(\h\w*\)\%(\w\|\s*=\)\@!"rs=s
      \ end="^\s*end\s\+\z1\s*;"

syn sync minlines=200

hi def link lbrStructure Structure
hi def link lbrStorageClass StorageClass
hi def link lbrKeyword Keyword
hi def link lbrConditional Conditional
hi def link lbrRepeat Repeat
hi def link lbrStatement Statement
hi def link lbrOperator Operator
hi def link lbrBoolean Boolean
hi def link lbrType Type
hi def link lbrBuiltin Function
hi def link lbrTime Special
hi def link lbrClassName Function
hi def link lbrEndName lbrClassName
hi def link lbrClassExtends lbrKeyword
hi def link lbrNumber Number
hi def link lbrQuotedIdent Identifier
hi def link lbrString String
hi def link lbrEscape SpecialChar
hi def link lbrEscapeError Error
hi def link lbrComment Comment
hi def link lbrCommentError Error
hi def link lbrTodo Todo

let b:current_syntax = 'lbr'
let &cpo = s:cpo_save
unlet s:cpo_save
