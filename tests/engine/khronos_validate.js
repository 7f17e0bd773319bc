// node khronos_validate.js FILE... — the Khronos glTF validator's verdict on each file, a line
// each: "<file> <errors> <warnings> <code>@<pointer>...". The validator is the npm package
// gltf-validator, at $LOOM_GLTF_VALIDATOR (its folder) or wherever node finds it; Loom itself
// never needs it (tests/engine/gltf_validate_test.cpp runs this when it is there).
const fs = require('fs');
const path = require('path');
const validator = require(process.env.LOOM_GLTF_VALIDATOR || 'gltf-validator');

function readBeside(file, uri) {
    return new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)),
                    (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
    });
}

async function validate(file) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
        uri: path.basename(file),
        maxIssues: 100,
        externalResourceFunction: (uri) => readBeside(file, uri),
    });
    const issues = report.issues.messages.filter((m) => m.severity <= 1)
                       .map((m) => `${m.code}@${m.pointer || ''}`);
    return `${file} ${report.issues.numErrors} ${report.issues.numWarnings} ${issues.join(' ')}`;
}

(async () => {
    for (const file of process.argv.slice(2)) {
        try {
            console.log(await validate(file));
        } catch (e) {
            console.log(`${file} -1 0 REJECTED ${e}`);
        }
    }
})();
