#!/bin/sh
# usage: vim_syntax.sh VIM SOURCE_ROOT [--selftest]
# Runs vim headless (Ex mode, no vimrc, no user plugins) with SOURCE_ROOT/editors/vim first in
# 'runtimepath' over tests/editors/sample.lbr and then every .lbr of stdlib/ and examples/;
# vim_syntax.vim checks the filetype, the ftplugin's options, the syntax groups, the folds, and
# that each file's last `end Name;` is still highlighted as code (no string or comment left open).
# --selftest: the same checks on broken copies of editors/vim must fail.
# Exit status 0 only if every check passed.
vim=$1
root=$2
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
find "$root/stdlib" "$root/examples" -name '*.lbr' | sort >"$tmp/corpus"
: >"$tmp/no-corpus"

run() {  # run RUNTIME_DIR OUT [CORPUS]: exit status of vim
    # --cmd runs before the file is read, so that the ftdetect autocommand sees it being opened
    "$vim" -Es -N -u NONE -i NONE -n --noplugin \
        --cmd "set runtimepath^=$1" --cmd 'filetype plugin on' --cmd 'syntax on' \
        --cmd "let g:lbr_test_out = '$2'" --cmd "let g:lbr_corpus = '${3:-$tmp/corpus}'" \
        -S "$root/tests/editors/vim_syntax.vim" "$root/tests/editors/sample.lbr" </dev/null
}

if [ "${3:-}" != "--selftest" ]; then
    run "$root/editors/vim" "$tmp/out"
    rc=$?
    grep -v '^ok: corpus' "$tmp/out"
    if [ "$rc" -ne 0 ] && ! grep -q '^FAILED' "$tmp/out"; then
        echo "FAILED: vim exited with status $rc before writing its results"
    fi
    exit "$rc"
fi

# broken copies: each must make vim_syntax.vim fail, with the failure expected
status=0
broken() {  # broken WHAT EXPECTED-FAILURE-ERE CORPUS EDIT-COMMAND...
    what=$1 expected=$2 corpus=$3
    shift 3
    rm -rf "$tmp/vim" && cp -R "$root/editors/vim" "$tmp/vim" && (cd "$tmp/vim" && "$@")
    if run "$tmp/vim" "$tmp/out" "$corpus"; then
        echo "FAILED: $what: the checks passed"; status=1
    elif grep -Eq "^FAILED: .*($expected)" "$tmp/out"; then
        echo "ok: $what: $(grep -Em1 "^FAILED: .*($expected)" "$tmp/out")"
    else
        echo "FAILED: $what: no failure matching '$expected' in:"; cat "$tmp/out"; status=1
    fi
}
# (the corpus only where the sample cannot show the fault: it is most of the time)
nc=$tmp/no-corpus
broken 'a syntax error in syntax/lbr.vim' 'no error while loading' "$nc" \
    sh -c 'echo "syn match lbrBroken \"\\\\(\"" >>syntax/lbr.vim'
broken 'no ftdetect' 'filetype is lbr' "$nc" rm ftdetect/lbr.vim
broken 'strings without escapes' 'lbrEscape' "$nc" \
    sed -i -e 's/ skip=+[^ ]*+//' -e 's/contains=lbrEscape,lbrEscapeError,/contains=/' syntax/lbr.vim
broken 'no class names after end' 'lbrEndName' "$nc" \
    sed -i 's/^syn keyword lbrKeyword end nextgroup=lbrEndName skipwhite$/syn keyword lbrKeyword end/' syntax/lbr.vim
broken 'block comments as keywords' 'not lbrStructure' "$nc" \
    sed -i '/^syn region lbrComment start=/d' syntax/lbr.vim
broken 'no fold region' 'fold level' "$nc" sed -i '/^syn region lbrClassFold/,/end=/d' syntax/lbr.vim
exit $status
