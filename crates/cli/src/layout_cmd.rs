//! `coop layout`: search the slaves' base placements on a grid for the best-conditioned feasible
//! layout ([`coop::layout`]), print the best ones and optionally write the best as a task file.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use clap::Args;
use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use coop::layout::{self, Evaluation, LayoutAxis, LayoutKey};
use coop::task::{Task, load_task};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Arguments of `coop layout`.
#[derive(Args, Debug)]
pub struct LayoutArgs {
    /// Task file (TOML; format in docs/task-format.md).
    task: PathBuf,
    /// The grid: KEY=START:STOP:COUNT items, comma-separated. KEY is `h` (every slave's base
    /// x, m), `b` (every slave's base |y|, m, each keeping its side), or ARM.x, ARM.y (m),
    /// ARM.yaw_deg for one arm's base.
    #[arg(long, value_name = "GRID")]
    grid: String,
    /// Steps N of each candidate's plan (newton mode).
    #[arg(long, value_name = "N", default_value_t = 100)]
    steps: usize,
    /// How many of the best layouts to list.
    #[arg(long, value_name = "K", default_value_t = 10)]
    top: usize,
    /// Write the best layout as a task file (the task with the slaves' bases moved).
    #[arg(long, value_name = "FILE")]
    write: Option<PathBuf>,
    /// With --write: replace FILE if it is there.
    #[arg(long, requires = "write")]
    force: bool,
    /// Run the candidates on this many threads (default: rayon's, one per core; more than the
    /// CPUs is capped, with a note). The ranking is the same on any number.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Leave the worker threads to the operating system's scheduler. By default each is pinned
    /// to a CPU of its own when the process may use at least as many CPUs as there are threads
    /// (unpinned, two workers can share one CPU for milliseconds while another idles).
    #[arg(long)]
    no_pin: bool,
    /// No progress bar (there is none anyway when standard error is not a terminal).
    #[arg(long)]
    quiet: bool,
}

/// The task's own value of each axis.
fn current_values(task: &Task, axes: &[LayoutAxis]) -> Vec<f64> {
    let master = task.system.master();
    let bases: Vec<_> = task
        .system
        .arms()
        .iter()
        .map(|a| a.world_from_base)
        .collect();
    let first_slave = (0..bases.len()).find(|&i| i != master).unwrap_or(0);
    axes.iter()
        .map(|axis| match axis.key {
            LayoutKey::H => bases[first_slave].translation.x,
            LayoutKey::B => bases[first_slave].translation.y.abs(),
            LayoutKey::X(i) => bases[i].translation.x,
            LayoutKey::Y(i) => bases[i].translation.y,
            LayoutKey::YawDeg(i) => bases[i].rotation.euler_angles().2.to_degrees(),
        })
        .collect()
}

/// Runs `coop layout`.
pub fn run(args: &LayoutArgs) -> anyhow::Result<()> {
    let task = load_task(&args.task)?;
    let axes = layout::parse_grid(&task, &args.grid).map_err(|e| anyhow::anyhow!("--grid: {e}"))?;
    check_options(args)?;
    let count = layout::candidate_count(&axes);
    let bar = progress_bar(count, args.quiet);
    let search = || layout::search(&task, &axes, args.steps, &|| bar.inc(1));
    let evaluations = coop::batch::thread_pool(crate::threads::capped(args.threads), !args.no_pin)
        .context("cannot start the thread pool")?
        .install(search);
    bar.finish_and_clear();
    let own = evaluate_own(&task, &axes, args.steps);
    let ranking = layout::ranking(&evaluations);
    let mut text = format!(
        "task {}: {count} layouts on the grid, {} feasible (newton, N = {}); score = the smallest \
         sigma_min of any arm along the path\n",
        task.name,
        ranking.len(),
        args.steps
    );
    text += &format!(
        "{}\n",
        ranking_table(&task, &axes, &evaluations, &ranking, args.top, &own)
    );
    text += &comparison(&evaluations, &ranking, &own);
    text += &infeasible_line(&evaluations);
    if let Some(&best) = ranking.first() {
        text += &edge_line(&axes, &evaluations[best].values);
    }
    if let (Some(file), Some(&best)) = (&args.write, ranking.first()) {
        let best = &evaluations[best];
        write_task(
            &task,
            &args.task,
            file,
            &layout::bases(&task, &axes, &best.values),
            &args.grid,
        )?;
        text += &format!("wrote the best layout to {}\n", file.display());
    }
    crate::stdout::print(&text)?;
    // No feasible layout is a failed search, with or without --write (docs/task-format.md).
    if ranking.is_empty() {
        let written = if args.write.is_some() {
            ", nothing written"
        } else {
            ""
        };
        bail!("no feasible layout on this grid{written}");
    }
    Ok(())
}

/// How many candidates are infeasible, by reason (empty when none is).
fn infeasible_line(evaluations: &[Evaluation]) -> String {
    let counts = layout::infeasible_counts(evaluations);
    if counts.is_empty() {
        return String::new();
    }
    let total: usize = counts.iter().map(|(_, n)| n).sum();
    let parts: Vec<String> = counts.iter().map(|(r, n)| format!("{n} {r}")).collect();
    format!("infeasible: {total} ({})\n", parts.join(", "))
}

/// A note when the best layout lies on the grid's edge: the optimum may lie beyond it.
fn edge_line(axes: &[LayoutAxis], best: &[f64]) -> String {
    let edges: Vec<String> = layout::on_edge(axes, best)
        .into_iter()
        .map(|k| {
            let (axis, value) = (&axes[k], best[k]);
            let (first, last) = (axis.values[0], axis.values[axis.values.len() - 1]);
            let side = if value == first { "first" } else { "last" };
            format!(
                "{} = {value:.4} (its {side} value; the grid spans {first:.4} to {last:.4})",
                axis.name
            )
        })
        .collect();
    if edges.is_empty() {
        return String::new();
    }
    format!(
        "the best layout lies on the grid's edge in {}: widen the grid there, a better one may \
         lie beyond\n",
        edges.join(" and ")
    )
}

/// Checks --steps, and refuses an existing --write file without --force before the search runs.
fn check_options(args: &LayoutArgs) -> anyhow::Result<()> {
    if !(1..=coop::planner::MAX_STEPS).contains(&args.steps) {
        bail!("--steps: {}", coop::task::steps_message(args.steps as i128));
    }
    if let Some(file) = &args.write
        && file.exists()
        && !args.force
    {
        bail!(
            "--write {}: the file is already there; pass --force to replace it",
            file.display()
        );
    }
    Ok(())
}

/// A progress bar over the `count` candidates on standard error; hidden with `quiet` or when
/// standard error is not a terminal.
fn progress_bar(count: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} layouts, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// The task's own layout, evaluated as a candidate for comparison.
fn evaluate_own(task: &Task, axes: &[LayoutAxis], steps: usize) -> Evaluation {
    let own_values = current_values(task, axes);
    layout::evaluate(
        task,
        &task
            .system
            .arms()
            .iter()
            .map(|a| a.world_from_base)
            .collect::<Vec<_>>(),
        steps,
        own_values,
    )
}

/// The `top` best layouts of `ranking`, then the task's own: the axes' values and the sigma_min
/// of each arm (or why the layout is infeasible).
fn ranking_table(
    task: &Task,
    axes: &[LayoutAxis],
    evaluations: &[Evaluation],
    ranking: &[usize],
    top: usize,
    own: &Evaluation,
) -> Table {
    let mut table = Table::new();
    table.load_style(UTF8_FULL_CONDENSED);
    let mut header = vec!["rank".to_owned()];
    header.extend(axes.iter().map(|a| a.name.clone()));
    header.push("min σ_min".into());
    header.extend(task.arms.iter().map(|a| format!("σ_min {}", a.name)));
    table.set_header(header);
    let row = |label: String, e: &Evaluation| {
        let mut row = vec![label];
        row.extend(e.values.iter().map(|v| format!("{v:.4}")));
        match (e.score(), &e.sigma_min) {
            (Some(score), Some(sigmas)) => {
                row.push(format!("{score:.4}"));
                row.extend(sigmas.iter().map(|s| format!("{s:.4}")));
            }
            _ => row.push(
                e.infeasible
                    .as_ref()
                    .map(ToString::to_string)
                    .unwrap_or_default(),
            ),
        }
        row
    };
    for (rank, &i) in ranking.iter().take(top).enumerate() {
        table.add_row(row((rank + 1).to_string(), &evaluations[i]));
    }
    table.add_row(row("task's own".into(), own));
    table
}

/// The line comparing the best layout's score with the task's own.
fn comparison(evaluations: &[Evaluation], ranking: &[usize], own: &Evaluation) -> String {
    match (ranking.first(), own.score()) {
        (Some(&best), Some(own_score)) => {
            let best_score = evaluations[best].score().unwrap_or(f64::NAN);
            format!(
                "best: {:.4} against the task's own {own_score:.4} ({:+.1} %)\n",
                best_score,
                (best_score / own_score - 1.0) * 100.0
            )
        }
        (None, _) => "no feasible layout on this grid\n".to_owned(),
        (Some(_), None) => "the task's own layout is not feasible\n".to_owned(),
    }
}

/// The task file with the slaves' `base` replaced by `bases` and `-layout` added to the task's
/// name, edited in place of those fields so that its comments and the order of its tables stay;
/// robot paths are rewritten relative to the new file's directory when it is another one.
fn write_task(
    task: &Task,
    source: &Path,
    file: &Path,
    bases: &[coop::se3::Isometry3<f64>],
    grid: &str,
) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(source)
        .with_context(|| format!("cannot read {}", source.display()))?;
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .with_context(|| format!("cannot parse {}", source.display()))?;
    let directory = |p: &Path| {
        std::fs::canonicalize(
            p.parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new(".")),
        )
    };
    let source_dir = directory(source)
        .with_context(|| format!("cannot resolve the directory of {}", source.display()))?;
    let file_dir = directory(file)
        .with_context(|| format!("--write {}: cannot resolve its directory", file.display()))?;
    let master = task.system.master();
    let mut arms =
        arm_tables(&mut doc).with_context(|| format!("{}: no [[arms]]", source.display()))?;
    for (index, ((arm, base), resolved)) in arms.iter_mut().zip(bases).zip(&task.arms).enumerate() {
        if index != master {
            set_value(*arm, "base", base_value(base)?);
        }
        if source_dir != file_dir && !resolved.embedded {
            let robot = std::fs::canonicalize(&resolved.robot_file)
                .unwrap_or_else(|_| resolved.robot_file.clone());
            // Task files use `/` on every platform.
            let parts: Vec<String> = coop::generate::relative_path(&file_dir, &robot)
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            set_value(*arm, "robot", parts.join("/").into());
        }
    }
    if let Some(section) = doc.get_mut("task").and_then(|t| t.as_table_like_mut())
        && let Some(name) = section.get("name").and_then(|n| n.as_str())
    {
        let renamed = format!("{name}-layout");
        set_value(section, "name", renamed.into());
    }
    let header = format!(
        "# Generated by `coop layout {} --grid \"{grid}\"`:\n\
         # the task with the slaves' bases at the best-conditioned feasible layout of the grid\n\
         # (docs/task-format.md).\n\n",
        source.display()
    );
    std::fs::write(file, header + &doc.to_string())
        .with_context(|| format!("--write {}: cannot write the file", file.display()))?;
    Ok(())
}

/// `base` as an inline table `{ xyz = [..], rpy_deg = [..] }`, in that order.
fn base_value(base: &coop::se3::Isometry3<f64>) -> anyhow::Result<toml_edit::Value> {
    let pose = layout::pose_table(base);
    let mut table = toml_edit::InlineTable::new();
    for key in ["xyz", "rpy_deg"] {
        if let Some(value) = pose.get(key) {
            let value: toml_edit::Value = value
                .to_string()
                .parse()
                .context("cannot write a base pose")?;
            table.insert(key, value);
        }
    }
    table.fmt();
    Ok(table.into())
}

/// The `[[arms]]` tables of `doc` (or the inline tables of an `arms = [..]` array), in order.
fn arm_tables(doc: &mut toml_edit::DocumentMut) -> Option<Vec<&mut dyn toml_edit::TableLike>> {
    match doc.get_mut("arms")? {
        toml_edit::Item::ArrayOfTables(arms) => Some(
            arms.iter_mut()
                .map(|t| t as &mut dyn toml_edit::TableLike)
                .collect(),
        ),
        toml_edit::Item::Value(toml_edit::Value::Array(arms)) => Some(
            arms.iter_mut()
                .filter_map(|v| v.as_inline_table_mut())
                .map(|t| t as &mut dyn toml_edit::TableLike)
                .collect(),
        ),
        _ => None,
    }
}

/// Sets `key` of `table` to `value`, keeping the old value's place and its surrounding spaces and
/// comment; a key that was not there is added at the table's end.
fn set_value(table: &mut dyn toml_edit::TableLike, key: &str, mut value: toml_edit::Value) {
    match table.get_mut(key) {
        Some(toml_edit::Item::Value(old)) => {
            *value.decor_mut() = old.decor().clone();
            *old = value;
        }
        Some(item) => *item = toml_edit::Item::Value(value),
        None => {
            table.insert(key, toml_edit::Item::Value(value));
        }
    }
}
