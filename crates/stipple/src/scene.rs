//! Reading a scene: every file in order through one `ri::Context` (the RenderMan state
//! machine), every error and warning reported with its place.
//!
//! The files form one stream, as a renderer sees them (options set in the first apply to
//! the second), but each keeps its own name in locations and its own directory for
//! `ReadArchive`. Diagnostics are printed after each file (the context collects them);
//! the unbalanced-block check runs once at the very end.
//!
//! `--check` drives the state machine into a sink that drops every primitive; otherwise
//! the sink is `render::Renderer`, run inside a rayon pool of `--threads` threads. The
//! renderer's own messages (its `Notice`s) are printed with the context's diagnostics.

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use ri::{Attributes, Context, Primitive, Severity, Sink, SinkError, TextureRequest};
use rib::Item;

use crate::cli::Cli;
use crate::report::Report;

/// A sink for `--check`: the state machine validates, nothing is rendered.
#[derive(Debug, Default)]
struct CheckSink {
    primitives: u64,
}

impl Sink for CheckSink {
    fn primitive(&mut self, _prim: &Primitive, _attrs: &Arc<Attributes>) -> Result<(), SinkError> {
        self.primitives += 1;
        Ok(())
    }

    /// The state machine has validated the request's arguments; making the map is the
    /// renderer's work, not the checker's.
    fn make_texture(&mut self, _request: &TextureRequest) -> Result<(), SinkError> {
        Ok(())
    }
}

/// `stipple [--check] FILE...`.
pub fn run(cli: &Cli, report: &mut Report) -> ExitCode {
    if cli.check {
        let mut ctx = Context::new(CheckSink::default());
        drive(&mut ctx, cli, report, |_, _| {});
        report.primitives = ctx.sink().primitives;
        return status(report);
    }
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(cli.threads.map_or(0, |n| n.get()))
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("stipple: cannot start the render threads: {e}");
            return ExitCode::FAILURE;
        }
    };
    pool.install(|| {
        let config = render::RenderConfig {
            progress: cli.progress,
            ..render::RenderConfig::default()
        };
        let mut ctx = Context::new(render::Renderer::new(config));
        drive(&mut ctx, cli, report, |r: &mut render::Renderer, report| {
            for n in r.take_notices() {
                if n.error {
                    report.error(&n);
                } else {
                    report.warning(&n);
                }
            }
        });
        let renderer = ctx.sink();
        report.primitives = renderer.stats().len() as u64;
        if cli.stats {
            eprint!("{}", render::format_table(renderer.stats()));
            if let Some(t) = renderer.time_shares() {
                eprintln!("{}", t.line());
            }
        }
        if cli.progress {
            for f in renderer.written() {
                eprintln!("stipple: wrote {}", f.display());
            }
        }
    });
    status(report)
}

/// Reads every file into the context, printing diagnostics and the sink's own messages
/// (`notices`) after each.
fn drive<S: Sink>(
    ctx: &mut Context<S>,
    cli: &Cli,
    report: &mut Report,
    notices: impl Fn(&mut S, &mut Report),
) {
    for file in &cli.files {
        read_file(ctx, file, report);
        notices(ctx.sink_mut(), report);
        if ctx.diagnostics().aborted() {
            break;
        }
    }
    if !ctx.diagnostics().aborted() {
        ctx.finish();
    }
    flush(ctx, report);
    notices(ctx.sink_mut(), report);
    // Errors that `ErrorHandler "ignore"` swallowed still make the scene faulty.
    let ignored = ctx.diagnostics().ignored_errors();
    if ignored > 0 {
        eprintln!("stipple: {ignored} errors not shown (ErrorHandler \"ignore\")");
        report.errors += ignored as u64;
    }
}

/// 0 when clean, 1 when the scene had errors.
fn status(report: &Report) -> ExitCode {
    if report.errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// Reads one file into the context, counting requests and printing its diagnostics.
fn read_file<S: Sink>(ctx: &mut Context<S>, file: &Path, report: &mut Report) {
    let name = file.display().to_string();
    report.file(&name);
    match rib::Reader::open(file) {
        Ok(reader) => {
            let items = reader.inspect(|item| match item {
                Ok(Item::Request(_)) => report.request(&name),
                Ok(Item::Comment { .. }) => report.comments += 1,
                Err(_) => {}
            });
            let path = (file.as_os_str() != "-").then_some(file);
            ctx.read_items(items, path);
        }
        Err(err) => report.rib_error(&err),
    }
    flush(ctx, report);
}

/// Prints (and counts) the diagnostics the context has collected so far.
fn flush<S: Sink>(ctx: &mut Context<S>, report: &mut Report) {
    for d in ctx.diagnostics_mut().drain() {
        match d.severity {
            Severity::Error => report.error(&d),
            Severity::Warning => report.warning(&d),
        }
    }
}
