//! Every mesh reader on arbitrary bytes: an error is fine, a panic is not. The first byte picks
//! the format; the rest is the file.
#![no_main]
use libfuzzer_sys::fuzz_target;

const EXTENSIONS: [&str; 6] = ["json", "node", "msh", "obj", "off", "ref"];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, body)) = data.split_first() else { return };
    let ext = EXTENSIONS[pick as usize % EXTENSIONS.len()];
    let dir = std::env::temp_dir().join(format!("hotmesh-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = if ext == "ref" {
        // The reference format is three files; split the body in three at 0xFF bytes.
        let mut parts = body.split(|&b| b == 0xFF);
        for name in ["points", "weights", "triangles"] {
            let _ = std::fs::write(dir.join(format!("m_{name}.txt")), parts.next().unwrap_or(&[]));
        }
        dir.join("m")
    } else {
        let p = dir.join(format!("m.{ext}"));
        if ext == "node" {
            // A .node needs its .ele: split at the first 0xFF.
            let mut parts = body.splitn(2, |&b| b == 0xFF);
            let _ = std::fs::write(&p, parts.next().unwrap_or(&[]));
            let _ = std::fs::write(dir.join("m.ele"), parts.next().unwrap_or(&[]));
        } else {
            let _ = std::fs::write(&p, body);
        }
        p
    };
    if let Ok(loaded) = hotmesh::io::load(&path, &hotmesh::io::LoadOptions::default()) {
        // Whatever loads must be a valid mesh the energies accept or reject with an error.
        let _ = hotmesh::energy::energy::<f64>(&loaded.mesh, &hotmesh::energy::EnergySpec::formula(hotmesh::energy::Star::Star1));
    }
});
