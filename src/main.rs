// The CLI prints through `outln!`/`errln!` (cli/console.rs), which do not
// panic when the stream cannot be written.
#![deny(clippy::print_stdout, clippy::print_stderr)]

use std::process::ExitCode;

// The unwinder linked in statically (libgcc_eh.a, which gcc's own
// `-static-libgcc` uses) rather than from libgcc_s.so: listed before the
// standard library's `-lgcc_s`, it leaves that library unneeded, so it is
// not loaded. Loading it ran its constructor, which runs `cpuid` (13 in its
// code), each a trap to the hypervisor on a virtual machine: ~0.1 ms of
// every process (`hyperfine -N -r 1000 'capsim --version'`: 1.12 -> 1.03 ms, median).
// A toolchain without libgcc_eh.a builds with `--no-default-features`.
#[cfg(all(target_os = "linux", target_env = "gnu", feature = "static-unwinder"))]
#[link(name = "gcc_eh", kind = "static")]
unsafe extern "C" {}

fn main() -> ExitCode {
    // A reader that stops early (`capsim list | head -1`) ends the process
    // as it ends any Unix tool, by SIGPIPE, not with a panic in `println!`
    // (Rust ignores SIGPIPE, so the write fails and `println!` panics).
    #[cfg(unix)]
    // SAFETY: before any thread starts; restores the default disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    capsim_cli::main()
}

#[path = "cli/mod.rs"]
mod capsim_cli;
