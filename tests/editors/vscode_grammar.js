#!/usr/bin/env node
'use strict';
// Checks editors/vscode with the engine VS Code itself uses for TextMate grammars
// (vscode-textmate on the oniguruma regex library compiled to wasm).
//
//   node vscode_grammar.js --root <source tree> corpus     every .lbr under stdlib/, examples/,
//                                                        tests/ tokenized: known scopes only,
//                                                        strings and comments closed, brackets
//                                                        balanced; known lines give known scopes
//   node vscode_grammar.js --root <source tree> manifest   package.json, language-configuration
//                                                        (folding markers pair up over the corpus),
//                                                        snippets (valid syntax, lexically clean)
//   node vscode_grammar.js --root <source tree> selftest   each check above fails on a broken
//                                                        input or a broken grammar copy
//   node vscode_grammar.js dump FILE                     each token of FILE with its scopes
//
// vscode-textmate and vscode-oniguruma come from NODE_PATH (tests/editors/CMakeLists.txt installs
// them with `npm ci` in the build tree). Exit status 0 only if every check passed.

const fs = require('fs');
const os = require('os');
const path = require('path');
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

// -------------------------------------------------------------------------------------------
// The scopes a token may carry, as whole paths from the root: anything else is a grammar bug
// (a typo in a scope name, a rule matching where it should not) or, with invalid.*, a lexical
// error in the file.

const ROOT = 'source.lbr';
const S = 'string.quoted.double.lbr';
const C = 'comment.block.lbr';
const L = 'comment.line.double-slash.lbr';
const TOP_LEVEL = [
    'comment.line.double-slash.lbr',
    'comment.block.lbr',
    'string.quoted.double.lbr',
    'keyword.control.lbr',
    'keyword.other.lbr',
    'keyword.other.section.lbr',
    'keyword.operator.logical.lbr',
    'keyword.operator.assignment.lbr',
    'keyword.operator.comparison.lbr',
    'keyword.operator.arithmetic.lbr',
    'keyword.operator.arithmetic.elementwise.lbr',
    'keyword.operator.range.lbr',
    'keyword.operator.wildcard.lbr',
    'storage.type.lbr',
    'storage.type.primitive.lbr',
    'storage.modifier.lbr',
    'support.type.lbr',
    'support.function.builtin.lbr',
    'variable.language.time.lbr',
    'variable.other.quoted.lbr',
    'constant.language.boolean.lbr',
    'constant.numeric.integer.lbr',
    'constant.numeric.float.lbr',
    'entity.name.type.lbr',
    'entity.name.type.class.lbr',
    'entity.name.namespace.lbr',
    'entity.other.inherited-class.lbr',
    'punctuation.terminator.lbr',
    'punctuation.separator.comma.lbr',
    'punctuation.accessor.lbr',
    'punctuation.section.parens.begin.lbr',
    'punctuation.section.parens.end.lbr',
    'punctuation.section.brackets.begin.lbr',
    'punctuation.section.brackets.end.lbr',
    'punctuation.section.braces.begin.lbr',
    'punctuation.section.braces.end.lbr',
];
const NESTED = [
    [S, 'punctuation.definition.string.begin.lbr'],
    [S, 'punctuation.definition.string.end.lbr'],
    [S, 'constant.character.escape.lbr'],
    [C, 'punctuation.definition.comment.begin.lbr'],
    [C, 'punctuation.definition.comment.end.lbr'],
    [L, 'punctuation.definition.comment.lbr'],
    ['variable.other.quoted.lbr', 'punctuation.definition.variable.begin.lbr'],
    ['variable.other.quoted.lbr', 'punctuation.definition.variable.end.lbr'],
];
// Lexical errors the grammar marks; not allowed in a file the compiler accepts.
const INVALID = [
    [S, 'invalid.illegal.unknown-escape.lbr'],
    ['invalid.illegal.unterminated-identifier.lbr'],
    ['invalid.illegal.stray-comment-end.lbr'],
    ['invalid.illegal.character.lbr'],
];
const pathKey = (scopes) => scopes.join(' ');
const ALLOWED = new Set([
    ROOT,
    ...TOP_LEVEL.map((s) => pathKey([ROOT, s])),
    ...NESTED.map((p) => pathKey([ROOT, ...p])),
]);
const INVALID_PATHS = new Set(INVALID.map((p) => pathKey([ROOT, ...p])));
// every scope name a grammar rule may give (checked before tokenizing anything)
const KNOWN_NAMES = new Set([ROOT, ...TOP_LEVEL, ...NESTED.flat(), ...INVALID.flat()]);

// Regions (begin/end rules): opened only by their begin punctuation, closed only by their end
// punctuation, all closed at the end of a file.
const REGIONS = {
    [S]: ['punctuation.definition.string.begin.lbr', 'punctuation.definition.string.end.lbr'],
    [C]: ['punctuation.definition.comment.begin.lbr', 'punctuation.definition.comment.end.lbr'],
};
const BRACKETS = {
    'punctuation.section.parens.begin.lbr': ['(', 'punctuation.section.parens.end.lbr'],
    'punctuation.section.brackets.begin.lbr': ['[', 'punctuation.section.brackets.end.lbr'],
    'punctuation.section.braces.begin.lbr': ['{', 'punctuation.section.braces.end.lbr'],
};
const CLOSERS = new Map(Object.values(BRACKETS).map(([open, end]) => [end, open]));

// -------------------------------------------------------------------------------------------
// Loading

let onigLib = null;
async function onig() {
    if (!onigLib) {
        const wasm = path.join(path.dirname(require.resolve('vscode-oniguruma')), 'onig.wasm');
        await oniguruma.loadWASM(fs.readFileSync(wasm).buffer);
        onigLib = {
            createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
            createOnigString: (s) => new oniguruma.OnigString(s),
        };
    }
    return onigLib;
}

// Every rule of a raw grammar, with a readable location (`repository.strings.patterns[0]`).
function* rules(node, where) {
    if (!node || typeof node !== 'object') return;
    yield [node, where];
    if (Array.isArray(node.patterns))
        for (let i = 0; i < node.patterns.length; ++i) yield* rules(node.patterns[i], `${where}.patterns[${i}]`);
    for (const key of ['captures', 'beginCaptures', 'endCaptures', 'whileCaptures']) {
        if (node[key])
            for (const [k, v] of Object.entries(node[key])) yield* rules(v, `${where}.${key}.${k}`);
    }
    if (node.repository)
        for (const [k, v] of Object.entries(node.repository)) yield* rules(v, `repository.${k}`);
}

// Reads a grammar file and checks it as a whole before any line is tokenized: vscode-textmate
// compiles a rule's regex only when a line first reaches the rule, so a broken regex in a rare
// rule would otherwise go unnoticed. Throws with the rule's location.
async function loadGrammar(file) {
    const text = fs.readFileSync(file, 'utf8');
    let raw;
    try {
        raw = JSON.parse(text);
    } catch (e) {
        throw new Error(`${file}: not valid JSON: ${e.message}`);
    }
    if (raw.scopeName !== ROOT)
        throw new Error(`${file}: scopeName is \`${raw.scopeName}\`, expected \`${ROOT}\``);
    const lib = await onig();
    for (const [rule, where] of rules(raw, 'grammar')) {
        for (const key of ['match', 'begin', 'end', 'while']) {
            if (rule[key] === undefined) continue;
            if (typeof rule[key] !== 'string')
                throw new Error(`${file}: ${where}.${key} is not a string`);
            // an end pattern may refer to the begin captures (\1); none does here, so compile as is
            try {
                lib.createOnigScanner([rule[key]]);
            } catch (e) {
                throw new Error(`${file}: ${where}.${key}: invalid regex \`${rule[key]}\`: ${e.message}`);
            }
        }
        if (rule.begin !== undefined && rule.end === undefined && rule.while === undefined)
            throw new Error(`${file}: ${where}: begin without end`);
        for (const key of ['name', 'contentName']) {
            if (rule[key] === undefined || rule === raw) continue; // the root's name is the language's
            for (const name of rule[key].split(/\s+/))
                if (!KNOWN_NAMES.has(name))
                    throw new Error(`${file}: ${where}.${key}: unknown scope \`${name}\``);
        }
        if (rule.include !== undefined) {
            const m = /^#(.+)$/.exec(rule.include);
            if (!(rule.include === '$self' || rule.include === '$base' || (m && raw.repository && m[1] in raw.repository)))
                throw new Error(`${file}: ${where}: include \`${rule.include}\` names no repository entry`);
        }
    }
    const registry = new vsctm.Registry({
        onigLib: Promise.resolve(lib),
        loadGrammar: async (scopeName) =>
            scopeName === ROOT ? vsctm.parseRawGrammar(text, file) : null,
    });
    const grammar = await registry.loadGrammar(ROOT);
    if (!grammar) throw new Error(`${file}: vscode-textmate did not load the grammar`);
    return grammar;
}

// -------------------------------------------------------------------------------------------
// Tokenizing and the checks on one text

function tokenize(grammar, text) {
    const lines = text.split(/\r\n|\r|\n/);
    const out = [];
    let stack = vsctm.INITIAL;
    for (let i = 0; i < lines.length; ++i) {
        const r = grammar.tokenizeLine(lines[i], stack, 1000);
        if (r.stoppedEarly) throw new Error(`line ${i + 1}: tokenizing took over 1 s`);
        for (const t of r.tokens)
            out.push({ line: i + 1, col: t.startIndex + 1, text: lines[i].slice(t.startIndex, t.endIndex), scopes: t.scopes });
        stack = r.ruleStack;
    }
    return { tokens: out, endDepth: stack.depth, lines: lines.length };
}

// The problems of one tokenized text, as `line:col: message` strings.
//   brackets: also require (), [], {} to pair up (a file the parser accepts)
//   invalid:  allow invalid.* scopes (a file with an expected lexical error)
function check(tokenized, { brackets = true, invalid = false } = {}) {
    const problems = [];
    const at = (t, msg) => problems.push(`${t.line}:${t.col}: ${msg} (token \`${t.text}\`, scopes ${t.scopes.join(' ')})`);
    let open = []; // region scopes the previous token was in
    let prev = null;
    const stack = [];
    for (const t of tokenized.tokens) {
        const key = pathKey(t.scopes);
        if (!ALLOWED.has(key) && !(invalid && INVALID_PATHS.has(key)))
            at(t, INVALID_PATHS.has(key) ? 'lexical error marked by the grammar' : 'unexpected scope path');
        const inside = t.scopes.filter((s) => s in REGIONS);
        for (const r of open)
            if (!inside.includes(r) && !prev.scopes.includes(REGIONS[r][1]))
                at(prev, `${r} left without its end punctuation`);
        for (const r of inside) {
            const first = !open.includes(r);
            if (first !== t.scopes.includes(REGIONS[r][0]))
                at(t, first ? `${r} entered without its begin punctuation` : `begin punctuation inside ${r}`);
        }
        if (prev)
            for (const r of open)
                if (inside.includes(r) && prev.scopes.includes(REGIONS[r][1]))
                    at(t, `${r} continues after its end punctuation`);
        open = inside;
        prev = t;
        if (brackets) {
            const last = t.scopes[t.scopes.length - 1];
            if (last in BRACKETS) stack.push({ t, open: BRACKETS[last][0] });
            else if (CLOSERS.has(last)) {
                const top = stack.pop();
                if (!top) at(t, `\`${t.text}\` closes nothing`);
                else if (top.open !== CLOSERS.get(last))
                    at(t, `\`${t.text}\` closes \`${top.open}\` opened at ${top.t.line}:${top.t.col}`);
            }
        }
    }
    if (tokenized.endDepth !== 1 || open.length)
        problems.push(`${tokenized.lines}:end: unterminated at the end of the text: still in ${open.join(', ') || `rule depth ${tokenized.endDepth}`}`);
    for (const { t, open: o } of stack) at(t, `\`${o}\` never closed`);
    return problems;
}

// Expected scopes of known lines: [line, [substring, scope it must carry, scope it must not carry?]...]
const KNOWN_LINES = [
    ['model Foo "doc"', [['model', 'storage.type.lbr'], ['Foo', 'entity.name.type.class.lbr'], ['"doc"', S]]],
    ['end Foo;', [['end', 'keyword.other.lbr'], ['Foo', 'entity.name.type.class.lbr'], [';', 'punctuation.terminator.lbr']]],
    ['partial block B', [['partial', 'storage.modifier.lbr'], ['block', 'storage.type.lbr'], ['B', 'entity.name.type.class.lbr']]],
    ['operator record Complex', [['operator record', 'storage.type.lbr'], ['Complex', 'entity.name.type.class.lbr']]],
    ['model extends Base', [['extends', 'keyword.other.lbr'], ['Base', 'entity.name.type.class.lbr']]],
    ["model 'my model'", [["'my model'", 'entity.name.type.class.lbr']]],
    ['  end for;', [['end', 'keyword.control.lbr'], ['for', 'keyword.control.lbr']]],
    ['// c', [['// c', L], ['//', 'punctuation.definition.comment.lbr']]],
    ['x = 1; // model y', [['model', L, 'storage.type.lbr']]],
    ['/* a "b" */ x', [['/* a "b" */', C, S], ['x', ROOT, C]]],
    ['y = 1.5e-3 + 2 + 3.E+4 + 1e5 + 2.;', [['1.5e-3', 'constant.numeric.float.lbr'], ['2', 'constant.numeric.integer.lbr'],
        ['3.E+4', 'constant.numeric.float.lbr'], ['1e5', 'constant.numeric.float.lbr'], ['2.', 'constant.numeric.float.lbr']]],
    ['y = 1.*x .^ 2 ./ z .+ w .- v', [['1', 'constant.numeric.integer.lbr'], ['.*', 'keyword.operator.arithmetic.elementwise.lbr'],
        ['.^', 'keyword.operator.arithmetic.elementwise.lbr'], ['./', 'keyword.operator.arithmetic.elementwise.lbr'],
        ['.+', 'keyword.operator.arithmetic.elementwise.lbr'], ['.-', 'keyword.operator.arithmetic.elementwise.lbr']]],
    ['x1 = a_2e3;', [['x1', ROOT, 'constant.numeric.integer.lbr'], ['a_2e3', ROOT, 'constant.numeric.float.lbr']]],
    ['der(x) = -x;', [['der', 'support.function.builtin.lbr'], ['(', 'punctuation.section.parens.begin.lbr'], ['=', 'keyword.operator.assignment.lbr']]],
    ['y := if pre(b) then sin(x) else max(a, b);', [[':=', 'keyword.operator.assignment.lbr'], ['if', 'keyword.control.lbr'],
        ['pre', 'support.function.builtin.lbr'], ['sin', 'support.function.builtin.lbr'], ['max', 'support.function.builtin.lbr']]],
    ['Real x(min = 0, max = 1);', [['Real', 'storage.type.primitive.lbr'], ['min', ROOT, 'support.function.builtin.lbr'], ['max', ROOT, 'support.function.builtin.lbr']]],
    ['  parameter SI.Angle phi(start = 0) = 1 "angle";', [['parameter', 'storage.modifier.lbr'], ['SI.Angle', 'entity.name.type.lbr'],
        ['phi', ROOT, 'entity.name.type.lbr'], ['"angle"', S]]],
    ['for i in 1:n loop', [['for', 'keyword.control.lbr'], ['i', ROOT, 'entity.name.type.lbr'], ['in', 'keyword.control.lbr'],
        [':', 'keyword.operator.range.lbr'], ['loop', 'keyword.control.lbr']]],
    ['s = "a \\"q\\" \\n";', [['\\"', 'constant.character.escape.lbr'], ['\\n', 'constant.character.escape.lbr']]],
    ["Real 'a b' = 1;", [["'a b'", 'variable.other.quoted.lbr']]],
    ['initial equation', [['initial', 'keyword.other.section.lbr'], ['equation', 'keyword.other.section.lbr']]],
    ['when initial() then reinit(w, 0); end when;', [['initial', 'support.function.builtin.lbr'], ['reinit', 'support.function.builtin.lbr'], ['end', 'keyword.control.lbr']]],
    ['within Lbrm.Rotational;', [['within', 'keyword.other.lbr'], ['Lbrm.Rotational', 'entity.name.namespace.lbr']]],
    ['import SI = Lbrm.Units;', [['import', 'keyword.other.lbr'], ['SI', 'entity.name.namespace.lbr'], ['Lbrm.Units', 'entity.name.namespace.lbr']]],
    ['import Lbrm.Blocks.*;', [['Lbrm.Blocks', 'entity.name.namespace.lbr'], ['*', 'keyword.operator.wildcard.lbr']]],
    ['extends Interfaces.PartialTwoFlanges(n = 2);', [['Interfaces.PartialTwoFlanges', 'entity.other.inherited-class.lbr']]],
    ['connect(a.flange_b, b.flange_a);', [['connect', 'keyword.other.lbr'], ['.', 'punctuation.accessor.lbr'], [',', 'punctuation.separator.comma.lbr']]],
    ['x = Connections.rooted(frame_a.R) and not b or time > 1 == true;', [['Connections.rooted', 'support.function.builtin.lbr'],
        ['and', 'keyword.operator.logical.lbr'], ['not', 'keyword.operator.logical.lbr'], ['time', 'variable.language.time.lbr'],
        ['>', 'keyword.operator.comparison.lbr'], ['==', 'keyword.operator.comparison.lbr'], ['true', 'constant.language.boolean.lbr']]],
    ['a = x[end, :];', [['[', 'punctuation.section.brackets.begin.lbr'], ['end', 'keyword.other.lbr'], [':', 'keyword.operator.range.lbr']]],
    ['stateSelect = StateSelect.prefer', [['StateSelect', 'support.type.lbr']]],
];

// Problems of the KNOWN_LINES checks (as strings), each line tokenized on its own.
function checkKnownLines(grammar, cases) {
    const problems = [];
    for (const [line, expects] of cases) {
        const { tokens } = tokenize(grammar, line);
        let from = 0;
        for (const [sub, want, wantNot] of expects) {
            const start = line.indexOf(sub, from);
            if (start < 0) throw new Error(`test bug: \`${sub}\` not in \`${line}\``);
            from = start;
            const end = start + sub.length;
            const covering = tokens.filter((t) => t.col - 1 < end && t.col - 1 + t.text.length > start);
            for (const t of covering) {
                if (!t.scopes.includes(want) || (wantNot && t.scopes.includes(wantNot)))
                    problems.push(`\`${line}\`: \`${sub}\` has scopes ${t.scopes.join(' ')} (part \`${t.text}\`), ` +
                        `expected ${want}${wantNot ? ` and not ${wantNot}` : ''}`);
            }
            if (want === ROOT && covering.some((t) => t.scopes.length !== 1))
                problems.push(`\`${line}\`: \`${sub}\` should carry no scope but the root`);
        }
    }
    return problems;
}

// The keywords of lang/syntax/lexer.cpp: each one alone gets a scope; a name before one is
// not mistaken for a declaration's type (the grammar's keyword lists are complete).
function lexerKeywords(root) {
    const src = fs.readFileSync(path.join(root, 'lang/syntax/lexer.cpp'), 'utf8');
    const m = /keywords\s*=\s*\{([^}]*)\}/.exec(src);
    if (!m) throw new Error('lang/syntax/lexer.cpp: no `keywords = {...}` array found');
    const kws = [...m[1].matchAll(/"([a-z]+)"/g)].map((x) => x[1]);
    if (kws.length < 50) throw new Error(`lang/syntax/lexer.cpp: only ${kws.length} keywords read`);
    return kws;
}

function checkKeywords(grammar, kws) {
    const problems = [];
    for (const kw of kws) {
        const alone = tokenize(grammar, kw).tokens;
        if (alone.length !== 1 || alone[0].scopes.length !== 2 || !ALLOWED.has(pathKey(alone[0].scopes)))
            problems.push(`keyword \`${kw}\` alone: ${alone.map((t) => `\`${t.text}\` ${t.scopes.join(' ')}`).join(', ')}`);
        const after = tokenize(grammar, `Foo ${kw}`).tokens;
        if (after[0].scopes.includes('entity.name.type.lbr'))
            problems.push(`\`Foo ${kw}\`: Foo taken for a declaration's type (keyword missing from a grammar list)`);
    }
    return problems;
}

// -------------------------------------------------------------------------------------------
// The corpus

function lbrFiles(root) {
    const out = [];
    const walk = (dir) => {
        for (const e of fs.readdirSync(dir, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
            const p = path.join(dir, e.name);
            if (e.isDirectory()) { if (e.name !== 'node_modules') walk(p); }
            else if (e.name.endsWith('.lbr')) out.push(p);
        }
    };
    for (const d of ['stdlib', 'examples', 'tests']) walk(path.join(root, d));
    return out;
}

// How a tests/lang case expects its own text to be lexed (from its `// expect error` lines):
// lexical: an unterminated string or comment, a bad escape or quoted identifier, which the
// grammar must flag too; syntax: some other parse error (brackets may not pair up).
// A case whose text is generated (`// generate:`) is all comments here.
function expectation(text) {
    if (/^\/\/ generate:/m.test(text)) return 'clean';
    const codes = [...text.matchAll(/^\s*\/\/ expect error.*\[(P\d+)\]/gm)].map((m) => m[1]);
    if (codes.some((c) => ['P004', 'P005', 'P014', 'P019'].includes(c))) return 'lexical';
    if (codes.length) return 'syntax';
    return 'clean';
}

function checkCorpus(grammar, root) {
    const files = lbrFiles(root);
    const problems = [];
    let tokens = 0, lines = 0, bytes = 0, lexical = 0;
    const seen = new Set();
    for (const file of files) {
        const rel = path.relative(root, file);
        const text = fs.readFileSync(file, 'utf8');
        const kind = rel.startsWith('tests' + path.sep) ? expectation(text) : 'clean';
        const tk = tokenize(grammar, text);
        tokens += tk.tokens.length; lines += tk.lines; bytes += text.length;
        if (rel === path.join('tests', 'editors', 'sample.lbr')) for (const t of tk.tokens) seen.add(pathKey(t.scopes));
        const found = check(tk, { brackets: kind === 'clean', invalid: kind !== 'clean' });
        if (kind === 'lexical') {
            // the grammar must see the error too
            ++lexical;
            const flagged = tk.endDepth !== 1 || tk.tokens.some((t) => INVALID_PATHS.has(pathKey(t.scopes)));
            if (!flagged) problems.push(`${rel}: expects a lexical error, but the grammar marks none`);
            for (const p of found) if (!/unterminated at the end/.test(p)) problems.push(`${rel}:${p}`);
        } else {
            for (const p of found) problems.push(`${rel}:${p}`);
        }
    }
    // every scope path a well-formed file can have occurs in the sample (else a rule is dead,
    // or the sample misses a construct)
    const unused = [...ALLOWED].filter((k) => !seen.has(k));
    for (const k of unused) problems.push(`tests/editors/sample.lbr: no token has the scope path ${k}`);
    if (files.length < 100) problems.push(`only ${files.length} .lbr files found under ${root}`);
    return { problems, summary: `${files.length} files (${lexical} with an expected lexical error), ${lines} lines, ${bytes} bytes, ${tokens} tokens` };
}

// -------------------------------------------------------------------------------------------
// The manifest, the language configuration and the snippets

function readJson(file) {
    try {
        return JSON.parse(fs.readFileSync(file, 'utf8'));
    } catch (e) {
        throw new Error(`${file}: ${e.message}`);
    }
}

// Parses VS Code snippet syntax (a subset of TextMate's): $n, ${n}, ${n:placeholder} (nested),
// ${n|a,b|}, $VAR, ${VAR:default}, escapes \$ \} \\. Returns the text with every placeholder at
// its default, or throws.
function expandSnippet(body) {
    let i = 0;
    const stops = new Set();
    const parse = (inPlaceholder) => {
        let out = '';
        while (i < body.length) {
            const c = body[i];
            if (c === '\\' && i + 1 < body.length && '$}\\'.includes(body[i + 1])) { out += body[i + 1]; i += 2; continue; }
            if (c === '}' && inPlaceholder) return out;
            if (c !== '$') { out += c; ++i; continue; }
            ++i;
            let m;
            if ((m = /^(\d+)/.exec(body.slice(i)))) { i += m[1].length; continue; }
            if ((m = /^[A-Z_][A-Z0-9_]*/.exec(body.slice(i)))) { i += m[0].length; continue; }
            if (body[i] !== '{') throw new Error(`\`$\` at ${i - 1} starts no tab stop or variable (write \\$)`);
            ++i;
            if ((m = /^(\d+)\|([^|]*)\|\}/.exec(body.slice(i)))) {
                stops.add(+m[1]); out += m[2].split(',')[0]; i += m[0].length; continue;
            }
            if (!(m = /^(\d+|[A-Z_][A-Z0-9_]*)(:?)/.exec(body.slice(i)))) throw new Error(`bad \`\${\` at ${i - 2}`);
            i += m[0].length;
            if (/^\d/.test(m[1])) stops.add(+m[1]);
            if (m[2]) out += parse(true);
            if (body[i] !== '}') throw new Error(`\`\${${m[1]}\` not closed`);
            ++i;
        }
        if (inPlaceholder) throw new Error('placeholder not closed');
        return out;
    };
    const text = parse(false);
    // a mirror without a placeholder ($1 alone) is a plain tab stop: valid
    return text;
}

function checkSnippets(grammar, snippets) {
    const problems = [];
    const entries = Object.entries(snippets);
    if (!entries.length) problems.push('no snippets');
    for (const [name, s] of entries) {
        const body = typeof s.body === 'string' ? [s.body] : s.body;
        if (typeof s.prefix !== 'string' || !s.prefix.trim()) problems.push(`snippet \`${name}\`: empty or missing prefix`);
        if (!Array.isArray(body) || !body.length || body.some((l) => typeof l !== 'string') || !body.join('').trim()) {
            problems.push(`snippet \`${name}\`: empty or missing body`);
            continue;
        }
        if (typeof s.description !== 'string' || !s.description) problems.push(`snippet \`${name}\`: no description`);
        let text;
        try {
            text = expandSnippet(body.join('\n'));
        } catch (e) {
            problems.push(`snippet \`${name}\`: ${e.message}`);
            continue;
        }
        // the expanded snippet is lexically clean lbr (its brackets pair up, nothing invalid)
        for (const p of check(tokenize(grammar, text))) problems.push(`snippet \`${name}\` expanded:${p}`);
    }
    return problems;
}

// Folding: over the corpus, every start marker (a long class definition) is closed by an end
// marker (`end Name;`) of the same name, in nesting order.
function checkFoldingMarkers(cfg, root) {
    const problems = [];
    const start = new RegExp(cfg.folding.markers.start);
    const end = new RegExp(cfg.folding.markers.end);
    const nameAfter = /^\s*(?:[a-z]+\s+)*?(?:model|block|connector|record|package|function|type|class|operator(?:\s+(?:record|function))?)\s+(?:extends\s+)?([A-Za-z_]\w*|'[^']*')/;
    let pairs = 0;
    for (const file of lbrFiles(root)) {
        const rel = path.relative(root, file);
        const text = fs.readFileSync(file, 'utf8');
        if (!rel.startsWith('stdlib') && !rel.startsWith('examples') && expectation(text) !== 'clean') continue;
        const stack = [];
        let inComment = false;
        text.split(/\r\n|\r|\n/).forEach((line, i) => {
            // block comments and the lines of a multi-line string hold no markers in practice;
            // skip lines inside /* */ so that commented-out code does not count
            if (inComment) { if (line.includes('*/')) inComment = false; return; }
            if (/^\s*\/\*/.test(line) && !line.includes('*/')) { inComment = true; return; }
            if (start.test(line) && !/^\s*\/\//.test(line)) {
                const m = nameAfter.exec(line);
                stack.push({ name: m ? m[1] : '?', line: i + 1 });
            } else if (end.test(line) && !/^\s*\/\//.test(line)) {
                const name = /end\s+(\S+?)\s*;/.exec(line)[1];
                const top = stack.pop();
                if (!top) problems.push(`${rel}:${i + 1}: fold end \`end ${name};\` without a start`);
                else if (top.name !== name) problems.push(`${rel}:${i + 1}: fold end \`end ${name};\` closes \`${top.name}\` of line ${top.line}`);
                else ++pairs;
            }
        });
        for (const s of stack) problems.push(`${rel}:${s.line}: fold start \`${s.name}\` never closed`);
    }
    if (pairs < 100) problems.push(`only ${pairs} folding marker pairs found`);
    return problems;
}

function checkIndentRules(cfg) {
    const problems = [];
    const inc = new RegExp(cfg.indentationRules.increaseIndentPattern);
    const dec = new RegExp(cfg.indentationRules.decreaseIndentPattern);
    const cases = [
        ['model Foo "doc"', true, false], ['  partial connector Flange', true, false],
        ['type Angle = Real(unit = "rad");', false, false], ['equation', true, true],
        ['initial equation', true, true], ['protected', true, true], ['  if x > 0 then', true, false],
        ['  for i in 1:n loop', true, false], ['  else', true, true], ['  elseif b then // c', true, true],
        ['  end if;', false, true], ['end Foo;', false, true], ['  x = 1;', false, false],
        ['  y = if a then b else c;', false, false], ['record R Real x; end R;', false, false],
    ];
    for (const [line, wantInc, wantDec] of cases) {
        if (inc.test(line) !== wantInc) problems.push(`increaseIndentPattern on \`${line}\`: ${!wantInc}`);
        if (dec.test(line) !== wantDec) problems.push(`decreaseIndentPattern on \`${line}\`: ${!wantDec}`);
    }
    return problems;
}

async function checkManifest(root) {
    const problems = [];
    const dir = path.join(root, 'editors/vscode');
    const pkg = readJson(path.join(dir, 'package.json'));
    const need = (cond, msg) => { if (!cond) problems.push(`package.json: ${msg}`); };
    need(/^[a-z0-9-]+$/.test(pkg.name || ''), 'name missing or not lowercase');
    need(typeof pkg.publisher === 'string' && pkg.publisher, 'no publisher (vsce needs one)');
    need(/^\d+\.\d+\.\d+$/.test(pkg.version || ''), 'version is not x.y.z');
    need(pkg.engines && pkg.engines.vscode === '^1.60.0', 'engines.vscode is not ^1.60.0');
    const c = pkg.contributes || {};
    const lang = (c.languages || []).find((l) => l.id === 'lbr');
    need(lang, 'no language `lbr` contributed');
    const gram = (c.grammars || []).find((g) => g.language === 'lbr');
    need(gram, 'no grammar for `lbr`');
    const snip = (c.snippets || []).find((s) => s.language === 'lbr');
    need(snip, 'no snippets for `lbr`');
    if (!lang || !gram || !snip) return problems;
    need(JSON.stringify(lang.extensions) === '[".lbr"]', 'the language\'s extensions are not [".lbr"]');
    for (const f of [lang.configuration, gram.path, snip.path])
        need(f && fs.existsSync(path.join(dir, f)), `\`${f}\` does not exist`);
    const grammarFile = path.join(dir, gram.path);
    need(gram.scopeName === readJson(grammarFile).scopeName, 'the grammar\'s scopeName differs from the file\'s');
    const grammar = await loadGrammar(grammarFile);

    const cfg = readJson(path.join(dir, lang.configuration));
    const needCfg = (cond, msg) => { if (!cond) problems.push(`language-configuration.json: ${msg}`); };
    needCfg(cfg.comments && cfg.comments.lineComment === '//', 'line comment is not //');
    needCfg(cfg.comments && JSON.stringify(cfg.comments.blockComment) === '["/*","*/"]', 'block comment is not /* */');
    for (const pair of ['()', '[]', '{}'])
        needCfg((cfg.brackets || []).some((b) => b[0] === pair[0] && b[1] === pair[1]), `no bracket pair ${pair}`);
    for (const q of ['"', "'", '(', '[', '{'])
        needCfg((cfg.autoClosingPairs || []).some((p) => p.open === q), `no auto-closing pair for ${q}`);
    for (const key of ['folding.markers.start', 'folding.markers.end', 'indentationRules.increaseIndentPattern',
        'indentationRules.decreaseIndentPattern', 'wordPattern']) {
        const v = key.split('.').reduce((o, k) => (o ? o[k] : undefined), cfg);
        try {
            new RegExp(v);
            if (typeof v !== 'string') throw new Error('missing');
        } catch (e) {
            problems.push(`language-configuration.json: ${key}: ${e.message}`);
        }
    }
    if (!problems.length) {
        problems.push(...checkFoldingMarkers(cfg, root).map((p) => `folding: ${p}`));
        problems.push(...checkIndentRules(cfg).map((p) => `indentation: ${p}`));
    }
    problems.push(...checkSnippets(grammar, readJson(path.join(dir, snip.path))));
    return problems;
}

// -------------------------------------------------------------------------------------------
// Self-test: every check fails on an input built to fail it.

async function selftest(root) {
    const grammarFile = path.join(root, 'editors/vscode/syntaxes/lbr.tmLanguage.json');
    const grammar = await loadGrammar(grammarFile);
    const raw = readJson(grammarFile);
    const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'lbr-grammar-'));
    const results = [];
    const expect = (what, problems, pattern) => {
        const ok = problems.some((p) => pattern.test(p));
        results.push(ok ? `ok: ${what}` : `FAILED: ${what}: expected a problem matching ${pattern}, got ${JSON.stringify(problems)}`);
    };
    const broken = async (what, edit, pattern) => {
        const copy = JSON.parse(JSON.stringify(raw));
        const text = edit(copy);
        const file = path.join(tmp, 'broken.tmLanguage.json');
        fs.writeFileSync(file, typeof text === 'string' ? text : JSON.stringify(copy));
        try {
            await loadGrammar(file);
            expect(what, ['loaded'], pattern);
        } catch (e) {
            expect(what, [e.message], pattern);
        }
    };
    const lex = (text, opts) => check(tokenize(grammar, text), opts);

    expect('an unclosed string is unterminated', lex('parameter String s = "abc;\nend M;'), /unterminated at the end.*string/);
    expect('an unclosed block comment is unterminated', lex('model M /* no end\nend M;'), /unterminated at the end.*comment\.block/);
    expect('a stray */ is a lexical error', lex('x = 1; */'), /lexical error.*stray-comment-end/);
    expect('a bad escape is a lexical error', lex('s = "\\q";'), /lexical error.*unknown-escape/);
    expect('an unclosed quoted identifier is a lexical error', lex("Real 'ab = 1;"), /lexical error.*unterminated-identifier/);
    expect('a character no token starts with', lex('x = 1 # 2;'), /lexical error.*invalid\.illegal\.character/);
    expect('an unclosed parenthesis', lex('x = f((1);'), /`\(` never closed/);
    expect('a bracket closing a parenthesis', lex('x = f(1];'), /`\]` closes `\(`/);
    expect('a closer without an opener', lex('x = 1);'), /`\)` closes nothing/);
    expect('a known line with a wrong expectation', checkKnownLines(grammar, [['model Foo', [['model', L]]]]), /expected comment/);
    expect('a snippet with an unclosed placeholder', checkSnippets(grammar, { bad: { prefix: 'x', description: 'd', body: ['model ${1:Name', 'end $1;'] } }), /not closed/);
    expect('a snippet with an empty body', checkSnippets(grammar, { bad: { prefix: 'x', description: 'd', body: [] } }), /empty or missing body/);
    expect('a snippet expanding to an unclosed string', checkSnippets(grammar, { bad: { prefix: 'x', description: 'd', body: ['s = "${1:a};'] } }), /unterminated/);

    await broken('a grammar that is not JSON', () => '{"scopeName": "source.lbr",', /not valid JSON/);
    await broken('a grammar with another scope name', (g) => { g.scopeName = 'source.modelica'; }, /scopeName/);
    await broken('a grammar with an invalid regex', (g) => { g.repository.numbers.patterns[1].match = '\\b([0-9]+'; }, /invalid regex/);
    await broken('a grammar with an unknown scope name', (g) => { g.repository.keywords.patterns[2].name = 'keyword.contrl.lbr'; }, /unknown scope `keyword.contrl.lbr`/);
    await broken('a grammar including a missing rule', (g) => { g.repository.code.patterns.push({ include: '#nothing' }); }, /names no repository entry/);
    await broken('a grammar with a begin rule without end', (g) => { delete g.repository.strings.patterns[0].end; }, /begin without end/);

    // a grammar that loads but tokenizes wrongly: its string region has no begin punctuation,
    // or it marks keywords with a scope path the test does not know
    const noPunct = JSON.parse(JSON.stringify(raw));
    delete noPunct.repository.strings.patterns[0].beginCaptures;
    const fileA = path.join(tmp, 'nopunct.tmLanguage.json');
    fs.writeFileSync(fileA, JSON.stringify(noPunct));
    expect('a region without its begin punctuation', check(tokenize(await loadGrammar(fileA), 's = "a";')), /entered without its begin punctuation/);
    const nested = JSON.parse(JSON.stringify(raw));
    nested.repository.keywords.patterns[2].name = 'comment.block.lbr keyword.control.lbr';
    const fileB = path.join(tmp, 'nested.tmLanguage.json');
    fs.writeFileSync(fileB, JSON.stringify(nested));
    expect('an unexpected scope path', check(tokenize(await loadGrammar(fileB), 'if x then')), /unexpected scope path/);

    fs.rmSync(tmp, { recursive: true, force: true });
    return results;
}

// -------------------------------------------------------------------------------------------

async function main() {
    const args = process.argv.slice(2);
    const r = args.indexOf('--root');
    const root = r >= 0 ? path.resolve(args[r + 1]) : path.resolve(__dirname, '../..');
    const mode = args.filter((a, i) => !a.startsWith('--') && !(r >= 0 && i === r + 1))[0] || 'corpus';
    const t0 = Date.now();
    let problems = [];
    if (mode === 'corpus') {
        const grammar = await loadGrammar(path.join(root, 'editors/vscode/syntaxes/lbr.tmLanguage.json'));
        problems.push(...checkKnownLines(grammar, KNOWN_LINES));
        problems.push(...checkKeywords(grammar, lexerKeywords(root)));
        const corpus = checkCorpus(grammar, root);
        problems.push(...corpus.problems);
        console.log(`tokenized ${corpus.summary}; ${KNOWN_LINES.length} known lines`);
    } else if (mode === 'manifest') {
        problems = await checkManifest(root);
    } else if (mode === 'dump') {
        // a look at the grammar's output: each token with its scopes below the root
        const file = args.filter((a, i) => !a.startsWith('--') && !(r >= 0 && i === r + 1))[1];
        const grammar = await loadGrammar(path.join(root, 'editors/vscode/syntaxes/lbr.tmLanguage.json'));
        for (const t of tokenize(grammar, fs.readFileSync(file, 'utf8')).tokens)
            if (t.text.trim()) console.log(`${t.line}:${t.col}\t${JSON.stringify(t.text)}\t${t.scopes.slice(1).join(' ')}`);
        return;
    } else if (mode === 'selftest') {
        const results = await selftest(root);
        for (const line of results) console.log(line);
        problems = results.filter((l) => !l.startsWith('ok'));
    } else {
        console.error(`usage: vscode_grammar.js [--root DIR] corpus|manifest|selftest|dump FILE (got \`${mode}\`)`);
        process.exit(64);
    }
    const shown = problems.slice(0, 60);
    for (const p of shown) console.error(`error: ${p}`);
    if (problems.length > shown.length) console.error(`... and ${problems.length - shown.length} more`);
    console.log(`${mode}: ${problems.length ? `${problems.length} problem(s)` : 'passed'} in ${Date.now() - t0} ms`);
    process.exit(problems.length ? 1 : 0);
}

main().catch((e) => {
    console.error(`error: ${e.message}`);
    process.exit(1);
});
