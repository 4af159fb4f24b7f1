// Runs the Khronos glTF validator (npm gltf-validator, pinned in package-lock.json) over each
// file named on the command line; fails on any error, warning or info-level issue it reports
// except those listed in `tolerated`, and prints the issues.
//   node validate_gltf.js FILE.gltf|FILE.glb...
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

// none: a file lbrm writes must be clean
const tolerated = new Set([]);

async function check(file) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {
        uri: path.basename(file),
        maxIssues: 100,
        externalResourceFunction: () => Promise.reject(new Error('no external resources')),
    });
    const issues = report.issues.messages.filter((m) => !tolerated.has(m.code));
    const counts = report.issues;
    console.log(`${file}: ${counts.numErrors} errors, ${counts.numWarnings} warnings, ` +
                `${counts.numInfos} infos, ${counts.numHints} hints; ` +
                `${report.info ? report.info.animationCount : '?'} animations, ` +
                `${report.info ? report.info.totalVertexCount : '?'} vertices`);
    // severity: 0 error, 1 warning, 2 info, 3 hint
    const bad = issues.filter((m) => m.severity <= 2);
    for (const m of issues) console.log(`  [${m.severity}] ${m.code} ${m.pointer || ''}: ${m.message}`);
    return bad.length === 0;
}

(async () => {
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
