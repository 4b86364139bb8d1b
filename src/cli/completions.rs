//! `capsim completions SHELL` (clap_complete) and `capsim man` (clap_mangen):
//! generated from the same clap definition as the parser, so they cannot drift.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

#[derive(Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

#[derive(Args)]
pub struct ManArgs {
    /// Write capsim.1 and one capsim-SUBCOMMAND.1 per subcommand into DIR
    /// (default: print capsim.1 to standard output).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The whole CLI built, its `help` subcommand's tree complete. clap copies
/// that tree (names, about texts) from the subcommands before it builds
/// them, and ours are built only when run (`defer`), so the copy lacks their
/// own subcommands (`capsim help sweep merge`): they are added to it here,
/// as clap makes its copies.
fn built() -> clap::Command {
    fn complete(help: clap::Command, real: &clap::Command) -> clap::Command {
        let bin = help.get_bin_name().unwrap_or(help.get_name()).to_string();
        let mut help = help;
        for sub in real.get_subcommands().filter(|s| s.get_name() != "help") {
            let name = sub.get_name().to_string();
            if help.find_subcommand(&name).is_none() {
                // (clap takes names as `&'static str`; this process prints
                // one script and ends.)
                let mut copy = clap::Command::new(name.clone().leak() as &str)
                    .bin_name(format!("{bin} {name}"))
                    .hide(sub.is_hide_set())
                    .disable_help_flag(true)
                    .disable_version_flag(true)
                    .disable_help_subcommand(true);
                if let Some(about) = sub.get_about() {
                    copy = copy.about(about.clone());
                }
                help = help.subcommand(copy);
            }
        }
        // (`mut_subcommands` keeps their order; `mut_subcommand` moves one last.)
        help.mut_subcommands(|h| match real.find_subcommand(h.get_name()) {
            Some(sub) if h.get_name() != "help" => complete(h, sub),
            _ => h,
        })
    }
    let mut cmd = super::command();
    cmd.build();
    let real = cmd.clone();
    cmd.mut_subcommand("help", |h| complete(h, &real))
}

/// Print the completion script for `a.shell` to standard output.
pub fn completions(a: CompletionsArgs) -> Result<ExitCode, CliError> {
    let mut cmd = built();
    // Into memory first: clap_complete panics when its writer fails.
    let mut script = vec![];
    clap_complete::generate(a.shell, &mut cmd, "capsim", &mut script);
    super::console::out_bytes(&script);
    Ok(ExitCode::SUCCESS)
}

fn render(cmd: &clap::Command) -> Vec<u8> {
    let mut buf = Vec::new();
    // Rendering into a Vec<u8> cannot fail for I/O reasons.
    let _ = clap_mangen::Man::new(cmd.clone()).render(&mut buf);
    buf
}

/// One page per subcommand (nested ones too), named as `man capsim-run`
/// expects: after `Command::build` clap names them `capsim-run`, …
fn pages(cmd: &clap::Command, out: &mut Vec<(String, Vec<u8>)>) {
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = sub.get_display_name().unwrap_or(sub.get_name());
        out.push((format!("{name}.1"), render(sub)));
        pages(sub, out);
    }
}

/// `capsim man`: the man pages, printed or written into `--out DIR`.
pub fn man(a: ManArgs) -> Result<ExitCode, CliError> {
    let mut cmd = super::command();
    cmd.build();
    let Some(dir) = a.out else {
        super::console::out_bytes(&render(&cmd));
        return Ok(ExitCode::SUCCESS);
    };
    // Checked and locked before the pages are made; what it made goes
    // again if nothing is written (a name too long left `a/b/` behind).
    let _out = super::output::prepare("--out", &dir)?;
    let mut all = vec![("capsim.1".to_string(), render(&cmd))];
    pages(&cmd, &mut all);
    let mut files = capsim::report::files::Files::new();
    for (file, bytes) in &all {
        files.add(file.as_str(), bytes.as_slice());
    }
    // One set: replaced together, not page by page (a signal waits).
    super::output::write_files(&dir, &files)?;
    outln!(
        "wrote {} man pages to {} (try: man -l {}/capsim-run.1)",
        all.len(),
        super::console::path(&dir),
        super::console::path(&dir)
    );
    Ok(ExitCode::SUCCESS)
}
