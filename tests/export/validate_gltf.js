// Runs the Khronos glTF validator (npm gltf-validator, pinned in package-lock.json) over each
// file named on the command line; fails on any error, warning or info-level issue it reports
// except those listed in `tolerated`, and prints the issues.
//   node validate_gltf.js FILE.gltf|FILE.glb...
//   node validate_gltf.js --selftest FILE.gltf    broken copies of FILE must be reported
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

// none: a file lbrm writes must be clean
const tolerated = new Set([]);

/// `label` names the file in the output; `bytes` are its contents (read from `label` if absent).
async function check(label, bytes = new Uint8Array(fs.readFileSync(label)), uri = label) {
    const report = await validator.validateBytes(bytes, {
        uri: path.basename(uri),
        maxIssues: 100,
        externalResourceFunction: () => Promise.reject(new Error('no external resources')),
    });
    const issues = report.issues.messages.filter((m) => !tolerated.has(m.code));
    const counts = report.issues;
    console.log(`${label}: ${counts.numErrors} errors, ${counts.numWarnings} warnings, ` +
                `${counts.numInfos} infos, ${counts.numHints} hints; ` +
                `${report.info ? report.info.animationCount : '?'} animations, ` +
                `${report.info ? report.info.totalVertexCount : '?'} vertices`);
    // severity: 0 error, 1 warning, 2 info, 3 hint
    const bad = issues.filter((m) => m.severity <= 2);
    for (const m of issues) {
        console.log(`  [${m.severity}] ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    return bad.length === 0;
}

// Copies of a good .gltf with one fault each, as JSON edits: the validator must report each.
const faults = {
    'a wrong minimum': (g) => { g.accessors[0].min[0] += 1; },
    'a matrix on an animated node': (g) => {
        const node = g.nodes[g.animations[0].channels[0].target.node];
        delete node.rotation;
        delete node.translation;
        node.matrix = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
    },
    'a rotation that is not a unit quaternion': (g) => {
        g.nodes[2].rotation = [0, 0, 0.5, 0.5];
    },
    'a node that is its own ancestor': (g) => { g.nodes[2].children.push(1); },
    'a wrong maximum time': (g) => {
        g.accessors[g.animations[0].samplers[0].input].max[0] = -1;
    },
};

async function selftest(file) {
    const good = JSON.parse(fs.readFileSync(file, 'utf8'));
    let ok = await check(file);
    for (const [what, fault] of Object.entries(faults)) {
        const copy = JSON.parse(JSON.stringify(good));
        fault(copy);
        const bytes = new Uint8Array(Buffer.from(JSON.stringify(copy)));
        const clean = await check(`${file} with ${what}`, bytes, file);
        if (clean) console.log(`selftest: ${what} was not reported`);
        ok = ok && !clean;
    }
    return ok;
}

(async () => {
    if (process.argv[2] === '--selftest' && process.argv.length === 4) {
        process.exit((await selftest(process.argv[3])) ? 0 : 1);
    }
    const files = process.argv.slice(2);
    if (files.length === 0) {
        console.error('usage: node validate_gltf.js FILE...');
        process.exit(64);
    }
    let ok = true;
    for (const f of files) {
        try {
            ok = (await check(f)) && ok;
        } catch (e) {
            console.log(`${f}: the validator failed: ${e}`);
            ok = false;
        }
    }
    process.exit(ok ? 0 : 1);
})();
