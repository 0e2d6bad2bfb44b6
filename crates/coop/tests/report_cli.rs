//! `coop report` (issue "Pictures", first part): the SVG figures, read back as text.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::path::{Path, PathBuf};

use common::*;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("report")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The curves of a plotters SVG: its 2-pixel polylines (axes, ticks, grid and limits are 1).
fn curves(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|element| {
            let tag = &element[..element.find('>').unwrap()];
            tag.contains("stroke-width=\"2\"")
        })
        .count()
}

/// The texts of an SVG (`<text ...>TEXT</text>`).
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let start = t.find('>').unwrap() + 1;
            let end = t.find("</text>").unwrap();
            t[start..end].trim().to_owned()
        })
        .collect()
}

#[test]
fn the_paper_report_has_one_curve_per_run_labelled_axes_and_the_joint_limits() {
    let dir = scratch("paper");
    let out = dir.to_str().unwrap();
    let args = [
        "report",
        "tasks/paper-rx90l.toml",
        "--steps",
        "40,400",
        "--mode",
        "open-loop,newton",
        "--out",
        out,
    ];
    stdout(&coop(&args));
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    for (name, y_label, count) in [
        ("fig7-eps-p.svg", "eps_p (mm)", 4),
        ("eps-o.svg", "eps_o (deg)", 4),
        ("sigma-min.svg", "sigma_min (m)", 3),
    ] {
        let svg = read(name);
        assert_eq!(curves(&svg), count, "{name}");
        let texts = texts(&svg);
        assert!(texts.iter().any(|t| t == "time (s)"), "{name}: {texts:?}");
        assert!(texts.iter().any(|t| t == y_label), "{name}: {texts:?}");
        assert!(
            texts.iter().any(|t| t.starts_with("paper-rx90l: ")),
            "{name}"
        );
    }
    let fig7 = texts(&read("fig7-eps-p.svg"));
    for label in [
        "open-loop, N = 40",
        "open-loop, N = 400",
        "newton, N = 40",
        "newton, N = 400",
    ] {
        assert!(fig7.iter().any(|t| t == label), "{label}: {fig7:?}");
    }
    for arm in 1..=3 {
        let svg = read(&format!("joints-arm{arm}.svg"));
        assert_eq!(curves(&svg), 6, "arm {arm}: six joints");
        let texts = texts(&svg);
        for j in 1..=6 {
            assert!(
                texts.iter().any(|t| t == &format!("q{j} limit")),
                "arm {arm} q{j}"
            );
        }
    }
    // Fig. 6: 13 snapshots, t = 0, 0.25, ..., 3 s (t_f = 3 s), each labelled with its time, and
    // per snapshot one thick line per arm (3) and the plate's outline.
    let fig6 = read("fig6-snapshots.svg");
    let labels: Vec<String> = texts(&fig6)
        .into_iter()
        .filter(|t| t.ends_with(" s"))
        .collect();
    let expected: Vec<String> = (0..13)
        .map(|k| format!("{:.2} s", k as f64 * 0.25))
        .collect();
    assert_eq!(labels, expected);
    let arms = fig6
        .split("<polyline")
        .skip(1)
        .filter(|e| e[..e.find('>').unwrap()].contains("stroke-width=\"3\""))
        .count();
    assert_eq!(arms, 13 * 3);
    // The same inputs give the same bytes; a second run refuses to overwrite without --force.
    let first = read("fig7-eps-p.svg");
    let stderr = failure(&coop(&args));
    assert!(stderr.contains("pass --force"), "{stderr}");
    let forced: Vec<&str> = args.iter().copied().chain(["--force"]).collect();
    stdout(&coop(&forced));
    assert_eq!(read("fig7-eps-p.svg"), first);
}

#[test]
fn a_four_arm_task_gets_a_joint_figure_per_arm() {
    let dir = scratch("four-arms");
    stdout(&coop(&[
        "report",
        "tasks/four-arms-panel.toml",
        "--steps",
        "40",
        "--mode",
        "newton",
        "--out",
        dir.to_str().unwrap(),
    ]));
    for arm in 1..=4 {
        assert!(dir.join(format!("joints-arm{arm}.svg")).exists());
    }
    let sigma = std::fs::read_to_string(dir.join("sigma-min.svg")).unwrap();
    assert_eq!(curves(&sigma), 4);
}

#[test]
fn plan_report_draws_the_figures_of_its_own_runs() {
    let dir = scratch("plan-report");
    let out = stdout(&coop(&[
        "plan",
        "tasks/two-arms-bar.toml",
        "--steps",
        "40,80",
        "--mode",
        "closed-loop",
        "--report",
        dir.to_str().unwrap(),
    ]));
    assert!(out.contains("closed-loop"), "{out}");
    let fig7 = std::fs::read_to_string(dir.join("fig7-eps-p.svg")).unwrap();
    assert_eq!(curves(&fig7), 2);
    assert!(texts(&fig7).iter().any(|t| t == "closed-loop, N = 80"));
    assert!(dir.join("joints-arm2.svg").exists());
}
