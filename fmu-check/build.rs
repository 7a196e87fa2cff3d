// C-variadic functions cannot be defined in stable Rust, and the FMI logger
// is variadic: a few lines of C format the message and hand it to Rust.
fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .compile("fmu_check_logger");
}
