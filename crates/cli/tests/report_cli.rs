//! `coop report` (issue "Pictures"): the SVG figures and report.html, read back as text. The
//! page in a browser: .ci/browser-test.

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
        let svg = read(&format!("joints-R{arm}.svg"));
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
    // The animation of the last run (newton, N = 400) is sampled to 301 instants, 0 to t_f.
    let scene = scene(&read("report.html"));
    let t: Vec<f64> = scene["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["t"].as_f64().unwrap())
        .collect();
    assert_eq!(t.len(), 301);
    assert_eq!((t[0], t[300]), (0.0, 3.0));
    assert!(t.windows(2).all(|w| w[0] < w[1]));
    // The same inputs give the same bytes; a second run refuses to overwrite without --force.
    let first = read("fig7-eps-p.svg");
    let html = read("report.html");
    let stderr = failure(&coop(&args));
    assert!(stderr.contains("pass --force"), "{stderr}");
    let forced: Vec<&str> = args.iter().copied().chain(["--force"]).collect();
    stdout(&coop(&forced));
    assert_eq!(read("fig7-eps-p.svg"), first);
    assert!(read("report.html") == html, "report.html changed");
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
        assert!(dir.join(format!("joints-R{arm}.svg")).exists());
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
    assert!(dir.join("joints-right.svg").exists());
}

#[test]
fn report_html_is_offline_and_its_box_sits_in_the_grippers() {
    let dir = scratch("html");
    let out = stdout(&coop(&[
        "report",
        "tasks/four-arms-panel.toml",
        "--steps",
        "40",
        "--mode",
        "closed-loop,newton",
        "--out",
        dir.to_str().unwrap(),
    ]));
    assert!(out.contains("report.html"), "{out}");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    // Nothing to fetch: the figures are inline, the scripts packed (base64 has no "://"), and
    // the page forbids any other source.
    assert!(!html.contains("://"), "a URL in the page");
    assert!(html.contains("content=\"default-src 'none'; script-src 'unsafe-inline' data:;"));
    assert_eq!(
        html.matches("<figure><svg role=\"img\"").count(),
        4 + 1 + 4,
        "four figures, the clearance figure (the RX-90L links are checked), four joint figures"
    );
    assert!(!html.contains("<img"));
    // The numbers are packed: the data block is a few strings, not an array per frame.
    let data = scene_data(&html);
    assert_eq!(data["frames"], 41);
    assert!(data["points"].is_string() && data["tools"].is_string());
    // The results table: one row per run.
    for run in [
        "<td>closed-loop</td><td>40</td>",
        "<td>newton</td><td>40</td>",
    ] {
        assert!(html.contains(run), "{run}");
    }

    let scene = scene(&html);
    let frames = scene["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 41, "N = 40: every instant");
    assert_eq!(scene["arms"].as_array().unwrap().len(), 4);
    assert_eq!(scene["run"], "newton, N = 40");
    let t: Vec<f64> = frames.iter().map(|f| f["t"].as_f64().unwrap()).collect();
    assert_eq!((t[0], t[40]), (0.0, 4.0));
    assert!(t.windows(2).all(|w| w[0] < w[1]));
    // The task's grasps, object_from_grasp: the tools must sit there on the animated box.
    let grasps = [
        [-0.7, -0.5, 0.0],
        [0.7, -0.5, 0.0],
        [0.7, 0.5, 0.0],
        [-0.7, 0.5, 0.0],
    ];
    let size = scene["object_size"].as_array().unwrap();
    assert_eq!(size.len(), 3);
    for frame in frames {
        let number = |v: &serde_json::Value| v.as_f64().unwrap();
        let o: Vec<f64> = frame["object"]
            .as_array()
            .unwrap()
            .iter()
            .map(number)
            .collect();
        let world_from_object = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(o[0], o[1], o[2]),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                o[6], o[3], o[4], o[5],
            )),
        );
        for (i, grasp) in grasps.iter().enumerate() {
            let tool: Vec<f64> = frame["tools"][i]
                .as_array()
                .unwrap()
                .iter()
                .map(number)
                .collect();
            let points: Vec<f64> = frame["points"][i]
                .as_array()
                .unwrap()
                .iter()
                .map(number)
                .collect();
            // Base, six joint origins, tool point; the last point is the tool's position.
            assert_eq!(points.len(), 3 * 8);
            assert_eq!(&points[21..], &tool[..3]);
            let expected = world_from_object * nalgebra::Point3::new(grasp[0], grasp[1], grasp[2]);
            let gap = (expected.coords - nalgebra::Vector3::new(tool[0], tool[1], tool[2])).norm();
            // Positions are f32 in the page (0.25 um within 4 m); the newton plan itself is
            // exact.
            assert!(
                gap < 5e-6,
                "arm {i} at t = {}: {gap} m from its grasp",
                frame["t"]
            );
        }
    }
}

#[test]
fn png_figures_have_the_svg_size_text_and_the_same_bytes_each_time() {
    use resvg::tiny_skia::Pixmap;
    let dir = scratch("png");
    let out = dir.to_str().unwrap();
    let args = [
        "report",
        "tasks/two-arms-bar.toml",
        "--steps",
        "40",
        "--mode",
        "newton",
        "--png",
        "--out",
        out,
    ];
    stdout(&coop(&args));
    for name in [
        "fig7-eps-p",
        "eps-o",
        "sigma-min",
        "fig6-snapshots",
        "joints-left",
        "joints-right",
    ] {
        let png = Pixmap::load_png(dir.join(format!("{name}.png"))).unwrap();
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        let root = tags(&svg, "svg")[0];
        let size = |key| attribute(root, key).unwrap().parse::<u32>().unwrap();
        assert_eq!(
            (png.width(), png.height()),
            (size("width"), size("height")),
            "{name}"
        );
        assert!(png.width() >= 900 && png.height() >= 560, "{name}");
        // The title is text: dark pixels in the band above the plot, where only the caption
        // is (no font would leave it white).
        let dark = (12..34)
            .flat_map(|y| (100..800).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let p = png.pixel(x, y).unwrap();
                p.red() < 100 && p.green() < 100 && p.blue() < 100
            })
            .count();
        assert!(dark > 200, "{name}: {dark} dark pixels in the title band");
    }
    let first = std::fs::read(dir.join("fig7-eps-p.png")).unwrap();
    let forced: Vec<&str> = args.iter().copied().chain(["--force"]).collect();
    stdout(&coop(&forced));
    assert!(std::fs::read(dir.join("fig7-eps-p.png")).unwrap() == first);
    // --png belongs to --report in `coop plan`.
    let stderr = failure(&coop(&["plan", "tasks/two-arms-bar.toml", "--png"]));
    assert!(
        stderr.contains("--png: it applies to the figures of --report"),
        "{stderr}"
    );
}

/// The paper task's report with the task file's own N and modes (nine runs), written once for
/// the tests that read it.
fn default_paper_report() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("paper-default");
        let out = dir.to_str().unwrap();
        stdout(&coop(&["report", "tasks/paper-rx90l.toml", "--out", out]));
        dir
    })
}

/// The joint figures of a report, by file name.
fn joint_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("joints-") && n.ends_with(".svg"))
        .collect();
    names.sort();
    names
}

#[test]
fn every_curve_of_a_figure_has_a_colour_of_its_own() {
    let dir = default_paper_report();
    for name in ["fig7-eps-p.svg", "eps-o.svg"] {
        let curves = curve_list(&std::fs::read_to_string(dir.join(name)).unwrap());
        assert_eq!(curves.len(), 9, "{name}: three modes times three N");
        let colours: std::collections::BTreeSet<&str> =
            curves.iter().map(|c| c.colour.as_str()).collect();
        assert_eq!(colours.len(), curves.len(), "{name}: {colours:?}");
    }
    // More arms than a qualitative palette has colours: still one colour per curve, and the 3D
    // view gives each arm its curve's colour.
    let ring = scratch("ring-12");
    let task = ring.join("ring.toml");
    let (task_path, out) = (task.to_str().unwrap(), ring.join("report"));
    stdout(&coop(&[
        "generate", "ring", "--arms", "12", "--out", task_path,
    ]));
    let out_path = out.to_str().unwrap();
    let args = ["report", task_path, "--steps", "40", "--mode", "newton"];
    stdout(&coop(&[&args[..], &["--out", out_path]].concat()));
    let sigma = curve_list(&std::fs::read_to_string(out.join("sigma-min.svg")).unwrap());
    assert_eq!(sigma.len(), 12);
    let colours: std::collections::BTreeSet<String> =
        sigma.iter().map(|c| c.colour.to_lowercase()).collect();
    assert_eq!(colours.len(), 12, "{colours:?}");
    let scene = scene(&std::fs::read_to_string(out.join("report.html")).unwrap());
    for (arm, curve) in scene["arms"].as_array().unwrap().iter().zip(&sigma) {
        assert_eq!(arm["colour"].as_str().unwrap(), curve.colour.to_lowercase());
    }
}

/// The plotting area of a plotters SVG in its own units: the extent of its grid lines.
fn plot_area(svg: &str) -> (f64, f64, f64, f64) {
    let mut area = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for tag in tags(svg, "line") {
        let at = |name| attribute(tag, name).unwrap().parse::<f64>().unwrap();
        for (x, y) in [(at("x1"), at("y1")), (at("x2"), at("y2"))] {
            area = (area.0.min(x), area.1.min(y), area.2.max(x), area.3.max(y));
        }
    }
    area
}

#[test]
fn legends_stand_outside_the_plotting_area() {
    let dir = default_paper_report();
    let mut names = vec!["fig7-eps-p.svg".to_owned(), "sigma-min.svg".to_owned()];
    names.extend(joint_files(dir));
    for name in names {
        let svg = std::fs::read_to_string(dir.join(&name)).unwrap();
        let (x0, y0, x1, y1) = plot_area(&svg);
        assert!(x0 < x1 && y0 < y1, "{name}: no grid");
        let labels: Vec<String> = if name.starts_with("fig7") {
            ["open-loop", "closed-loop", "newton"]
                .iter()
                .flat_map(|m| [40, 400, 1000].map(|n| format!("{m}, N = {n}")))
                .collect()
        } else if name.starts_with("sigma") {
            vec!["R1".into(), "R2".into(), "R3".into()]
        } else {
            (1..=6)
                .flat_map(|j| [format!("q{j}"), format!("q{j} limit")])
                .collect()
        };
        for label in &labels {
            // The label's box: from its anchor, one font size down, 0.5 em per character.
            let tag = svg
                .split("<text")
                .skip(1)
                .find(|t| {
                    let text = &t[t.find('>').unwrap() + 1..];
                    text.trim_start().starts_with(&format!("{label}\n"))
                })
                .unwrap_or_else(|| panic!("{name}: no label {label}"));
            let at = |n| attribute(tag, n).unwrap().parse::<f64>().unwrap();
            let (x, y, size) = (at("x"), at("y"), at("font-size"));
            let width = 0.5 * size * label.len() as f64;
            let apart = x + width < x0 || x > x1 || y + size < y0 || y > y1;
            assert!(
                apart,
                "{name}: label {label} at ({x}, {y}) inside the plot ({x0}, {y0})-({x1}, {y1})"
            );
        }
    }
}

#[test]
fn curves_are_drawn_finer_than_a_pixel() {
    let dir = default_paper_report();
    let mut names = vec![
        "fig7-eps-p.svg".to_owned(),
        "eps-o.svg".to_owned(),
        "sigma-min.svg".to_owned(),
    ];
    names.extend(joint_files(dir));
    for name in names {
        let curves = curve_list(&std::fs::read_to_string(dir.join(&name)).unwrap());
        // A staircase moves by whole pixels: its finest step between neighbouring vertices is
        // one pixel. A smooth curve has steps well under that.
        let finest = curves
            .iter()
            .flat_map(|c| c.points.windows(2).map(|w| (w[1].1 - w[0].1).abs()))
            .filter(|&dy| dy > 0.0)
            .fold(f64::INFINITY, f64::min);
        assert!(finest < 0.5, "{name}: steps of {finest} px at least");
        let off_grid = curves
            .iter()
            .flat_map(|c| &c.points)
            .filter(|(x, y)| x.fract() != 0.0 || y.fract() != 0.0)
            .count();
        let all: usize = curves.iter().map(|c| c.points.len()).sum();
        assert!(
            2 * off_grid > all,
            "{name}: {off_grid} of {all} vertices between pixels"
        );
    }
}

#[test]
fn joint_figures_are_named_after_their_arms() {
    let dir = default_paper_report();
    let expected = ["joints-R1.svg", "joints-R2.svg", "joints-R3.svg"];
    assert_eq!(joint_files(dir), expected);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    for name in expected {
        assert!(
            html.contains(&format!("<figcaption>{name}</figcaption>")),
            "{name}"
        );
    }
    // Two arm names that give the same file name (`.` is not kept, and some file systems do
    // not tell case apart): each figure gets the arm's number too, and both are kept.
    let scratch = scratch("arm-names");
    std::fs::create_dir_all(&scratch).unwrap();
    let robots = Path::new(REPO).join("robots");
    let text = std::fs::read_to_string(Path::new(REPO).join("tasks/two-arms-bar.toml"))
        .unwrap()
        .replace("\"left\"", "\"Bar.1\"")
        .replace("\"right\"", "\"bar_1\"")
        .replace("../robots", robots.to_str().unwrap());
    let task = scratch.join("task.toml");
    std::fs::write(&task, text).unwrap();
    let out = scratch.join("report");
    stdout(&coop(&[
        "report",
        task.to_str().unwrap(),
        "--steps",
        "40",
        "--mode",
        "newton",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(
        joint_files(&out),
        ["joints-Bar_1.1.svg", "joints-bar_1.2.svg"]
    );
    let first = texts(&std::fs::read_to_string(out.join("joints-Bar_1.1.svg")).unwrap());
    assert!(first.iter().any(|t| t.contains("arm Bar.1 ")), "{first:?}");
}

#[test]
fn the_paper_report_html_is_under_a_megabyte() {
    let html = default_paper_report().join("report.html");
    let bytes = std::fs::metadata(html).unwrap().len();
    assert!(bytes < 1_000_000, "report.html: {bytes} bytes");
}

#[test]
fn a_long_plan_is_animated_at_no_more_than_2000_instants_from_start_to_end() {
    let dir = scratch("long-plan");
    let out = dir.to_str().unwrap();
    let args = ["report", "tasks/two-arms-bar.toml", "--steps", "5000"];
    stdout(&coop(
        &[&args[..], &["--mode", "open-loop", "--out", out]].concat(),
    ));
    let scene = scene(&std::fs::read_to_string(dir.join("report.html")).unwrap());
    let t: Vec<f64> = scene["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["t"].as_f64().unwrap())
        .collect();
    assert!(t.len() > 1 && t.len() <= 2000, "{} frames", t.len());
    assert_eq!((t[0], t[t.len() - 1]), (0.0, 2.0));
    assert!(t.windows(2).all(|w| w[0] < w[1]));
}
