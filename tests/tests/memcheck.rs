//! valgrind memcheck over 1000 life cycles of both FMUs: no
//! invalid read, write, free or use of uninitialised memory, and nothing
//! definitely or indirectly lost (each instance owns its variable table and
//! frees it, so unloading the library leaves nothing behind).

#[test]
fn valgrind_finds_no_invalid_access_and_no_leak() {
    let out = std::process::Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=99",
            env!("CARGO_BIN_EXE_fmu-cycles"),
            "1000",
        ])
        .output()
        .expect("valgrind is installed (scripts/install-test-deps.sh)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("1000 cycles"));
    assert!(stderr.contains("ERROR SUMMARY: 0 errors"), "{stderr}");
    assert!(
        stderr.contains("definitely lost: 0 bytes in 0 blocks"),
        "{stderr}"
    );
    assert!(
        stderr.contains("indirectly lost: 0 bytes in 0 blocks"),
        "{stderr}"
    );
}
