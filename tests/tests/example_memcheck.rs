//! valgrind memcheck over 20 life cycles of every example FMU (the
//! Reference FMUs' models on the toolkit, FMI 2.0 and 3.0, Co-Simulation
//! and Model Exchange): no invalid access, nothing definitely or indirectly
//! lost.

#[test]
fn valgrind_finds_no_invalid_access_and_no_leak_in_the_examples() {
    let out = std::process::Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=99",
            env!("CARGO_BIN_EXE_example-cycles"),
            "20",
        ])
        .output()
        .expect("valgrind is installed (scripts/install-test-deps.sh)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("20 cycles of 13 example FMUs"));
    assert!(stderr.contains("ERROR SUMMARY: 0 errors"), "{stderr}");
    for lost in ["definitely lost: 0 bytes", "indirectly lost: 0 bytes"] {
        assert!(
            stderr.contains(lost) || stderr.contains("All heap blocks were freed"),
            "{stderr}"
        );
    }
}
