" Checks editors/vim on sample.lbr, the current buffer (run by vim_syntax.sh): the filetype,
" the ftplugin's options, the syntax groups at chosen places (and where a group must not be),
" the folds. Writes its findings to g:lbr_test_out; exits with status 1 if one failed.
let s:log = []
let s:failed = 0

function! s:Check(ok, what) abort
  call add(s:log, (a:ok ? 'ok: ' : 'FAILED: ') . a:what)
  if !a:ok
    let s:failed += 1
  endif
endfunction

" An error while starting (sourcing the ftdetect, ftplugin or syntax file) is in v:errmsg.
call s:Check(v:errmsg ==# '', 'no error while loading the file (v:errmsg: "' . v:errmsg . '")')
call s:Check(&filetype ==# 'lbr', 'filetype is lbr (got "' . &filetype . '")')
call s:Check(get(b:, 'current_syntax', '') ==# 'lbr', 'syntax lbr loaded')
call s:Check(&commentstring ==# '// %s', 'commentstring is "// %s" (got "' . &commentstring . '")')
call s:Check(&shiftwidth == 2 && &expandtab, 'shiftwidth 2 with expandtab')

" Sourcing the syntax file again raises no error (inside try, any error is an exception).
try
  syntax clear
  unlet! b:current_syntax
  runtime! syntax/lbr.vim
  call s:Check(get(b:, 'current_syntax', '') ==# 'lbr', 'syntax/lbr.vim sourced again without error')
catch
  call s:Check(0, 'syntax/lbr.vim sourced again: ' . v:exception)
endtry

" The group at the first match of `pattern` (its \zs marks the place), from the top.
function! s:GroupAt(pattern) abort
  call cursor(1, 1)
  let [l, c] = searchpos(a:pattern, 'cW')
  if l == 0
    return '<pattern not found>'
  endif
  return synIDattr(synID(l, c, 1), 'name')
endfunction

function! s:Expect(pattern, group) abort
  let got = s:GroupAt(a:pattern)
  call s:Check(got ==# a:group, printf('%-40s %s (got "%s")', a:pattern, a:group, got))
endfunction

function! s:ExpectNot(pattern, group) abort
  let got = s:GroupAt(a:pattern)
  call s:Check(got !=# a:group && got !=# '<pattern not found>',
        \ printf('%-40s not %s (got "%s")', a:pattern, a:group, got))
endfunction

" comments and strings
call s:Expect('^// A \zssample', 'lbrComment')
call s:Expect('(\zsTODO is', 'lbrTodo')
call s:Expect('^/\* A \zsblock', 'lbrComment')
call s:Expect('quotes", ''quotes'' and \zsmodel end', 'lbrComment')
call s:ExpectNot('quotes", ''quotes'' and \zsmodel end', 'lbrStructure')
call s:Expect('not nested: /\* \zscloses', 'lbrComment')
call s:Expect('"a shaft \zsend"', 'lbrString')
call s:ExpectNot('"a shaft \zsend"', 'lbrKeyword')
call s:Expect('"\zstab', 'lbrString')
call s:Expect('"tab\zs\\t', 'lbrEscape')
call s:Expect('quote\zs\\"', 'lbrEscape')
call s:Expect('backslash\zs\\\\ ', 'lbrEscape')
call s:Expect('backslash\\\\ \zsnewline', 'lbrString')
" class kinds and names, after the kind and after `end`
call s:Expect('^\zspackage EditorSample', 'lbrStructure')
call s:Expect('^package \zsEditorSample', 'lbrClassName')
call s:Expect('^\s*\zsconnector Flange', 'lbrStructure')
call s:Expect('^\s*connector \zsFlange', 'lbrClassName')
call s:Expect('^\s*\zsend Flange;', 'lbrKeyword')
call s:Expect('^\s*end \zsFlange;', 'lbrEndName')
call s:Expect('^\s*partial block \zsSISO', 'lbrClassName')
call s:Expect('^\s*type \zsAngle', 'lbrClassName')
call s:Expect('\zsenumeration(', 'lbrStructure')
call s:Expect('^end \zsEditorSample;', 'lbrEndName')
" prefixes, sections, statements
call s:Expect('^\s*\zspartial block', 'lbrStorageClass')
call s:Expect('^\s*\zsflow Real', 'lbrStorageClass')
call s:Expect('^\s*\zsparameter Integer n', 'lbrStorageClass')
call s:Expect('\zsfinal quantity', 'lbrStorageClass')
call s:Expect('^\s*\zsimport SI', 'lbrKeyword')
call s:Expect('^\s*\zsextends SISO', 'lbrKeyword')
call s:Expect('^\s*\zsequation', 'lbrKeyword')
call s:Expect('^\s*\zsinitial equation', 'lbrKeyword')
call s:Expect('^\s*initial \zsequation', 'lbrKeyword')
call s:Expect('^\s*\zsalgorithm', 'lbrKeyword')
call s:Expect('^\s*\zsprotected', 'lbrStorageClass')
call s:Expect('^\s*\zswhile i', 'lbrRepeat')
call s:Expect('i < 3 \zsloop', 'lbrRepeat')
call s:Expect('^\s*\zsif i == 2', 'lbrConditional')
call s:Expect('^\s*\zsbreak', 'lbrStatement')
call s:Expect('^\s*end \zsif;', 'lbrConditional')
call s:ExpectNot('^\s*end \zsif;', 'lbrEndName')
call s:Expect('^\s*end \zswhile;', 'lbrRepeat')
call s:Expect('^\s*for i \zsin 1', 'lbrRepeat')
call s:Expect('^\s*\zswhen sample', 'lbrConditional')
call s:Expect('^\s*\zselsewhen', 'lbrConditional')
call s:Expect('\<\zsannotation(', 'lbrKeyword')
call s:Expect('^\s*\zsconnect(', 'lbrKeyword')
" types, builtins, literals
call s:Expect('= \zsReal(final', 'lbrType')
call s:Expect('^\s*\zsInteger i;', 'lbrType')
call s:Expect('= \zsStateSelect.prefer', 'lbrType')
call s:Expect('\zsder(phi', 'lbrBuiltin')
call s:Expect('\zssin(phi', 'lbrBuiltin')
call s:Expect('\zsnoEvent(', 'lbrBuiltin')
call s:Expect('\zszeros(n)', 'lbrBuiltin')
call s:Expect('\zssample(0', 'lbrBuiltin')
call s:Expect('\zspre(on)', 'lbrBuiltin')
call s:Expect('\zsedge(on)', 'lbrBuiltin')
call s:Expect('\zsassert(', 'lbrBuiltin')
call s:Expect('k(\zsmin = 0', '')
call s:ExpectNot('k(min = 0, \zsmax = 10', 'lbrBuiltin')
call s:Expect('= \zstime > 0.5', 'lbrTime')
call s:Expect('0.5 \zsand not', 'lbrOperator')
call s:Expect('or \zsfalse;', 'lbrBoolean')
call s:Expect('= \zs1.5e-3', 'lbrNumber')
call s:Expect('= 1.5e\zs-3', 'lbrNumber')
call s:Expect('{1, 2} .\* {\zs3', 'lbrNumber')
call s:ExpectNot('{1, 2} \zs.\* {3', 'lbrNumber')
call s:Expect('\zs''quoted name''', 'lbrQuotedIdent')
call s:Expect('^\s*\zstau_link := 0', '')

" folds: one level per long class definition; a short one (type Angle = ...) is no fold
setlocal foldmethod=syntax
call s:Check(foldlevel(1) == 0, 'no fold at the first comment (foldlevel ' . foldlevel(1) . ')')
let s:pkg = search('^package EditorSample', 'cw')
call s:Check(foldlevel(s:pkg) == 1, 'package line at fold level 1 (got ' . foldlevel(s:pkg) . ')')
let s:phi = search('^\s*Angle phi;', 'cw')
call s:Check(foldlevel(s:phi) == 2, 'connector body at fold level 2 (got ' . foldlevel(s:phi) . ')')
let s:type = search('^\s*type Angle', 'cw')
call s:Check(foldlevel(s:type) == 1, 'short class definition opens no fold (got ' . foldlevel(s:type) . ')')
let s:end = search('^end EditorSample;', 'cw')
call s:Check(foldlevel(s:end) == 1 && foldlevel(s:end + 1) == 0, 'the package fold ends at its end')

" the corpus: at each file's last `end Name;` the syntax is back in code (no string or comment
" left open, the class name recognized)
let s:files = readfile(g:lbr_corpus)
let s:checked = 0
for s:f in s:files
  execute 'silent edit' fnameescape(s:f)
  let s:l = search('^\s*end\s\+\%(\%(if\|for\|when\|while\)\>\)\@!\h\w*\s*;', 'bw')
  if &filetype !=# 'lbr' || s:l == 0
    call s:Check(0, 'corpus: ' . s:f . ': filetype "' . &filetype . '", last `end Name;` at line ' . s:l)
    continue
  endif
  let s:c = match(getline(s:l), 'end')
  let s:at_end = synIDattr(synID(s:l, s:c + 1, 1), 'name')
  let s:at_name = synIDattr(synID(s:l, s:c + 5, 1), 'name')
  call s:Check(s:at_end ==# 'lbrKeyword' && s:at_name ==# 'lbrEndName',
        \ printf('corpus: %s:%d: end Name; in code (got "%s", "%s")', s:f, s:l, s:at_end, s:at_name))
  let s:checked += 1
endfor
call s:Check(s:checked >= 50 || empty(s:files), 'corpus: ' . s:checked . ' files checked')

call writefile(s:log + [printf('%d checks, %d failed', len(s:log), s:failed)], g:lbr_test_out)
if s:failed
  cquit
endif
qall!
