//! The platforms an FMU carries binaries for, and how each binary is built (docs/platforms.md).
//!
//! - linux64: the developer's own toolchain (rustup), as every other build of the workspace.
//! - win64, aarch64-linux, darwin64: Debian's Rust (`rustc-web`, `cargo-web`, `rust-web-src`),
//!   which rebuilds the standard library for any target (`-Zbuild-std`, allowed on a stable
//!   compiler by `RUSTC_BOOTSTRAP=1`); rustup cannot fetch other targets on this kind of machine.
//!   Linked by mingw-w64 (win64), Debian's aarch64 cross gcc (aarch64-linux) and zig through
//!   cargo-zigbuild (darwin64: an x86_64 and an arm64 slice, joined by llvm-lipo into one
//!   universal dylib). `scripts/setup.sh --cross` installs all of it, pinned.
//!
//! Cross builds go to `target/cross`, apart from the native `target/`: another compiler would
//! rebuild the native artefacts each time.

use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Aarch64Linux,
    Darwin64,
}

pub const ALL: [Platform; 4] = [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux, Platform::Darwin64];

impl Platform {
    /// The folder under `binaries/` (FMI 2.0's names; aarch64-linux as FMI 3.0 and fmpy name it).
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// FMI 3.0's folders for this platform's binary (`<arch>-<os>`): the macOS binary holds both
    /// slices, so it serves both.
    pub fn folders_fmi3(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-linux"],
            Platform::Win64 => &["x86_64-windows"],
            Platform::Aarch64Linux => &["aarch64-linux"],
            Platform::Darwin64 => &["x86_64-darwin", "aarch64-darwin"],
        }
    }

    /// The platform of an FMI 2.0 binaries folder.
    pub fn of_folder(folder: &str) -> Option<Platform> {
        ALL.iter().copied().find(|p| p.folder() == folder)
    }

    pub fn parse(name: &str) -> Result<Vec<Platform>, String> {
        if name == "all" {
            return Ok(ALL.to_vec());
        }
        name.split(',')
            .map(|n| {
                ALL.into_iter()
                    .find(|p| p.folder() == n.trim())
                    .ok_or_else(|| format!("--platforms: unknown platform {n:?} (known: linux64, win64, aarch64-linux, darwin64, all)"))
            })
            .collect()
    }

    /// The shared library's file name inside `binaries/<folder>/`.
    pub fn library(self, identifier: &str) -> String {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => format!("{identifier}.so"),
            Platform::Win64 => format!("{identifier}.dll"),
            Platform::Darwin64 => format!("{identifier}.dylib"),
        }
    }

    /// Rust targets of this platform's binary (darwin64: both slices), and the deployment target
    /// of each macOS slice.
    fn targets(self) -> &'static [(&'static str, Option<&'static str>)] {
        match self {
            Platform::Linux64 => &[("x86_64-unknown-linux-gnu", None)],
            Platform::Win64 => &[("x86_64-pc-windows-gnu", None)],
            Platform::Aarch64Linux => &[("aarch64-unknown-linux-gnu", None)],
            // The oldest macOS each architecture's Rust target supports.
            Platform::Darwin64 => &[("x86_64-apple-darwin", Some("10.12")), ("aarch64-apple-darwin", Some("11.0"))],
        }
    }
}

/// Builds `package`'s cdylib for the platform and returns the bytes of its binary.
pub fn build(root: &Path, target_dir: &Path, package: &str, identifier: &str, platform: Platform) -> Result<Vec<u8>, String> {
    let crate_name = package.replace('-', "_");
    if platform == Platform::Linux64 {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        run(Command::new(&cargo)
            .args(["rustc", "--release", "--lib", "-q", "-p", package, "--features", "fmi-export", "--crate-type", "cdylib"])
            .current_dir(root))?;
        let so = target_dir.join("release").join(format!("lib{crate_name}.so"));
        return std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()));
    }
    let cross_dir = target_dir.join("cross");
    let mut slices = Vec::new();
    for &(target, macos) in platform.targets() {
        let mut cmd = cross_cargo(root, platform)?;
        cmd.args(["rustc", "--release", "--lib", "-q", "-p", package, "--features", "fmi-export", "--crate-type", "cdylib"])
            .args(["--target", target, "-Zbuild-std=std,panic_abort", "--target-dir"])
            .arg(&cross_dir)
            .current_dir(root)
            .env("RUSTC_BOOTSTRAP", "1")
            .env("RUSTC", "/usr/bin/rustc")
            .env("RUSTDOC", "/usr/bin/rustdoc");
        // fmi-sys's bindgen parses the FMI headers for the target: clang's own headers, and for
        // macOS zig's libc headers (no SDK here).
        let mut clang_args = format!("-isystem {}", clang_include()?.display());
        if let Some(version) = macos {
            clang_args += &format!(" -isystem {}", zig_darwin_include(root)?.display());
            // rustc looks for the macOS SDK (xcrun) and warns on every build when it finds none;
            // zig links against its own libSystem stubs and needs none, so an empty folder of
            // the SDK's name answers the search.
            let sdk = cross_dir.join("MacOSX.sdk");
            std::fs::create_dir_all(&sdk).map_err(|e| format!("{}: {e}", sdk.display()))?;
            cmd.env("SDKROOT", &sdk);
            cmd.env("MACOSX_DEPLOYMENT_TARGET", version)
                // Stripping a Mach-O needs rust-objcopy, which Debian's Rust lacks; the release
                // profile has no debug info to strip.
                .env("CARGO_PROFILE_RELEASE_STRIP", "false");
        }
        cmd.env(format!("BINDGEN_EXTRA_CLANG_ARGS_{target}"), clang_args);
        match platform {
            Platform::Win64 => cmd.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", "x86_64-w64-mingw32-gcc"),
            Platform::Aarch64Linux => cmd.env("CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER", "aarch64-linux-gnu-gcc"),
            _ => &mut cmd,
        };
        if macos.is_some() {
            // The install name an importer's dlopen records: relative to the loader, not this
            // machine's build folder. After `--`: for this crate only, so std is built once.
            cmd.arg("--").arg(format!("-Clink-arg=-Wl,-install_name,@rpath/{}", platform.library(identifier)));
        }
        eprintln!("fmu-build: building {identifier} for {target}");
        run(&mut cmd)?;
        let file = match platform {
            Platform::Win64 => format!("{crate_name}.dll"),
            Platform::Darwin64 => format!("lib{crate_name}.dylib"),
            _ => format!("lib{crate_name}.so"),
        };
        slices.push(cross_dir.join(target).join("release").join(file));
    }
    if platform == Platform::Darwin64 {
        let universal = cross_dir.join(format!("{identifier}-universal.dylib"));
        run(Command::new(tool("llvm-lipo")?).arg("-create").args(&slices).arg("-output").arg(&universal))?;
        slices = vec![universal];
    }
    std::fs::read(&slices[0]).map_err(|e| format!("{}: {e}", slices[0].display()))
}

/// Debian's cargo for a cross build; for darwin64 through cargo-zigbuild, which finds that cargo
/// and zig on the PATH it is given.
fn cross_cargo(root: &Path, platform: Platform) -> Result<Command, String> {
    let debian = Path::new("/usr/bin/cargo");
    if !debian.is_file() || !Path::new("/usr/bin/rustc").is_file() {
        return Err("cross builds need Debian's Rust (/usr/bin/cargo, /usr/bin/rustc): run scripts/setup.sh --cross".into());
    }
    if platform != Platform::Darwin64 {
        return Ok(Command::new(debian));
    }
    let venv = root.join(".venv-cross").join("bin");
    let zigbuild = venv.join("cargo-zigbuild");
    if !zigbuild.is_file() {
        return Err(format!("{} is missing: run scripts/setup.sh --cross", zigbuild.display()));
    }
    let mut cmd = Command::new(zigbuild);
    let path = std::env::var("PATH").unwrap_or_default();
    cmd.env("PATH", format!("{}:/usr/bin:{path}", venv.display()));
    // Let zig find its own cache, not the caller's: the session may not own $HOME's.
    cmd.env_remove("CARGO");
    Ok(cmd)
}

/// clang's builtin headers (stddef.h and the like), from Debian's libclang-dev.
fn clang_include() -> Result<PathBuf, String> {
    let mut found: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .map_err(|e| e.to_string())?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("llvm-")))
        .flat_map(|llvm| std::fs::read_dir(llvm.join("lib/clang")).into_iter().flatten().flatten().map(|e| e.path().join("include")))
        .filter(|p| p.join("stddef.h").is_file())
        .collect();
    found.sort();
    found.pop().ok_or_else(|| "no clang headers under /usr/lib/llvm-*/lib/clang/*/include: install libclang-dev".into())
}

/// zig's macOS libc headers, from the ziglang package of .venv-cross.
fn zig_darwin_include(root: &Path) -> Result<PathBuf, String> {
    let lib = root.join(".venv-cross/lib");
    std::fs::read_dir(&lib)
        .map_err(|e| format!("{}: {e} (run scripts/setup.sh --cross)", lib.display()))?
        .flatten()
        .map(|e| e.path().join("site-packages/ziglang/lib/libc/include/any-darwin-any"))
        .find(|p| p.is_dir())
        .ok_or_else(|| "zig's darwin headers are missing: run scripts/setup.sh --cross".into())
}

/// An LLVM tool of Debian's llvm package, by its plain or versioned name.
pub fn tool(name: &str) -> Result<PathBuf, String> {
    let path = std::env::var("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path).chain([PathBuf::from("/usr/bin")]) {
        for candidate in [name.to_string(), format!("{name}-14"), format!("{name}-15"), format!("{name}-16")] {
            let p = dir.join(&candidate);
            if p.is_file() {
                return Ok(p);
            }
        }
    }
    Err(format!("{name} not found: install Debian's llvm (scripts/setup.sh --cross)"))
}

fn run(cmd: &mut Command) -> Result<(), String> {
    let status = cmd.status().map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{:?} failed ({status})", cmd.get_program()))
    }
}
