//! `fmu-current FMU...`: exit status 0 if every FMU was bundled from the
//! working tree's sources, 1 with the reason otherwise (the Python tests'
//! staleness check; the Rust tests call `mrf_tools::fingerprint` directly).

fn main() {
    let workspace = mrf_tools::bundle::workspace_root();
    let mut stale = false;
    for path in std::env::args_os().skip(1) {
        if let Err(e) = mrf_tools::fingerprint::ensure_current(&workspace, path.as_ref()) {
            eprintln!("{e:#}");
            stale = true;
        }
    }
    std::process::exit(i32::from(stale));
}
