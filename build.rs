//! Sets the run-time search path of every binary, test and bench to the libtorch folder that
//! torch-sys linked against (it sets none itself), so the programs run without
//! `LD_LIBRARY_PATH`. The folder is resolved through the `.libtorch` link to its real place.
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_TCH_LIBTORCH_LIB");
    if let Ok(lib) = std::env::var("DEP_TCH_LIBTORCH_LIB") {
        let lib = std::fs::canonicalize(&lib).unwrap_or_else(|_| lib.into());
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
    }
}
