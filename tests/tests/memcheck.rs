//! valgrind memcheck over 1000 life cycles of both FMUs (issue 5).
//!
//! Invalid reads, writes, frees and uses of uninitialised memory: none.
//! Leaks: none per cycle. What valgrind reports as lost is the FMU's
//! write-once table (variables, GUID; about 48 kB), allocated at the first
//! fmi2Instantiate and unreachable once the importer dlclose()s the library;
//! the test shows it is the same after 10 cycles as after 1000.

fn memcheck(cycles: usize) -> (String, u64) {
    let out = std::process::Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=none",
            env!("CARGO_BIN_EXE_fmu-cycles"),
            &cycles.to_string(),
        ])
        .output()
        .expect("valgrind is installed (scripts/install-test-deps.sh)");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("{cycles} cycles")));
    let lost = |kind: &str| -> u64 {
        stderr
            .lines()
            .find(|l| l.contains(kind))
            .and_then(|l| l.split(':').nth(1))
            .and_then(|s| s.trim().split(' ').next())
            .map(|n| n.replace(',', "").parse().unwrap_or(0))
            .unwrap_or(0)
    };
    (
        stderr.clone(),
        lost("definitely lost:") + lost("indirectly lost:"),
    )
}

#[test]
fn valgrind_finds_no_invalid_access_and_no_leak_per_cycle() {
    let (few, lost_few) = memcheck(10);
    let (many, lost_many) = memcheck(1000);
    for report in [&few, &many] {
        assert!(report.contains("ERROR SUMMARY: 0 errors"), "{report}");
    }
    assert_eq!(
        lost_few, lost_many,
        "memory lost grows with the number of cycles:\n{many}"
    );
    assert!(lost_many < 100_000, "{lost_many} bytes lost");
    println!("1000 cycles: 0 errors, {lost_many} bytes lost once (the static table at dlclose)");
}
