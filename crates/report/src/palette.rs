//! The colours of a figure's curves and of the arms in the 3D view: a qualitative palette
//! chosen for a white background, then generated colours, all distinct however many curves a
//! figure has (a figure shows one curve per run, joint or arm, and a task may have 256 arms).

use std::collections::HashSet;

use plotters::style::{Color, HSLColor, RGBColor};

/// The first colours, in this order: dark enough for thin lines on white, far apart in hue.
const QUALITATIVE: [RGBColor; 8] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 60, 200),
    RGBColor(0, 140, 60),
    RGBColor(230, 130, 0),
    RGBColor(150, 40, 170),
    RGBColor(0, 150, 170),
    RGBColor(120, 80, 20),
    RGBColor(90, 90, 90),
];

/// Successive generated hues turn by the golden angle: each lands in the widest gap left by
/// the ones before, so neighbours in a legend stay far apart in hue.
const GOLDEN_TURN: f64 = 0.381_966_011_250_105_1;

/// Generated colours cycle through these lightnesses, which multiplies the hues that read as
/// different on white.
const LIGHTNESS: [f64; 3] = [0.40, 0.28, 0.52];

/// How far apart (Euclidean, in 8-bit RGB) a generated colour must first be from every colour
/// taken before it: a rough measure of looking different, enough to keep a generated red off
/// the palette's red. Once a run of candidates all fall nearer, the distance shrinks (a figure
/// of hundreds of curves cannot keep them all that far apart); distinct they always are.
const APART: f64 = 80.0;
const TRIES_PER_DISTANCE: usize = 64;

/// `n` pairwise distinct colours: [`QUALITATIVE`], then golden-angle hues at saturation 0.8,
/// each at least the current distance from all colours before it.
pub(crate) fn palette(n: usize) -> Vec<RGBColor> {
    let mut colours: Vec<RGBColor> = QUALITATIVE.iter().take(n).copied().collect();
    let mut taken: HashSet<RGBColor> = colours.iter().copied().collect();
    let (mut apart, mut misses) = (APART, 0);
    // The sequence of hues is dense in [0, 1) and the distance falls to zero: it never runs
    // out of new colours.
    for k in 0usize.. {
        if colours.len() >= n {
            break;
        }
        let hue = (k as f64 * GOLDEN_TURN).fract();
        let (r, g, b) = HSLColor(hue, 0.8, LIGHTNESS[k % LIGHTNESS.len()]).rgb();
        let colour = RGBColor(r, g, b);
        let nearest = colours
            .iter()
            .map(|c| distance(*c, colour))
            .fold(f64::INFINITY, f64::min);
        if nearest >= apart && taken.insert(colour) {
            colours.push(colour);
            misses = 0;
        } else {
            misses += 1;
            if misses == TRIES_PER_DISTANCE {
                (apart, misses) = (apart * 0.8, 0);
            }
        }
    }
    colours
}

fn distance(a: RGBColor, b: RGBColor) -> f64 {
    let d = |x: u8, y: u8| f64::from(x) - f64::from(y);
    (d(a.0, b.0).powi(2) + d(a.1, b.1).powi(2) + d(a.2, b.2).powi(2)).sqrt()
}

/// `#rrggbb`, as the page's script and CSS take a colour.
pub(crate) fn hex(colour: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", colour.0, colour.1, colour.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_colours_are_the_qualitative_palette() {
        assert_eq!(palette(3), QUALITATIVE[..3]);
        assert_eq!(palette(8), QUALITATIVE);
    }

    #[test]
    fn colours_stay_distinct_far_beyond_the_palette() {
        let n = coop::task::MAX_ARMS * 4;
        let colours = palette(n);
        assert_eq!(colours.len(), n);
        let distinct: HashSet<_> = colours.iter().collect();
        assert_eq!(distinct.len(), n);
        // A longer palette starts as the shorter one: a curve keeps its colour.
        assert_eq!(palette(20), colours[..20]);
    }

    #[test]
    fn the_first_generated_colours_keep_well_away_from_the_palette() {
        let colours = palette(16);
        for (k, generated) in colours[8..].iter().enumerate() {
            for (j, earlier) in colours[..8 + k].iter().enumerate() {
                let d = distance(*generated, *earlier);
                assert!(d >= APART, "colour {} is {d:.0} from colour {j}", 8 + k);
            }
        }
    }

    #[test]
    fn hex_is_the_page_form() {
        assert_eq!(hex(RGBColor(200, 30, 0)), "#c81e00");
    }
}
