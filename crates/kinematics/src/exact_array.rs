//! [`ExactArray`]: a fixed-length array field of the robot and task formats that refuses a list
//! of any other length.
//!
//! The `toml` crate fills a `[f64; 3]` from the first three numbers of a longer array and drops
//! the rest without a word (`xyz = [0, 0, 0, 1]` would be read as the origin), so the formats
//! read such fields through this type instead; the task format of the `coop` crate uses it too.

use serde::de::{Deserialize, Deserializer, Error};

/// Exactly `N` values of `T`; any other length is a deserialisation error naming both lengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactArray<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for ExactArray<T, N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let values = Vec::<T>::deserialize(deserializer)?;
        let len = values.len();
        <[T; N]>::try_from(values)
            .map(ExactArray)
            .map_err(|_| D::Error::invalid_length(len, &format!("an array of {N} values").as_str()))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[derive(serde::Deserialize)]
    struct Pose {
        xyz: ExactArray<f64, 3>,
    }

    #[test]
    fn three_numbers_are_read_and_other_lengths_refused() {
        let pose: Pose = toml::from_str("xyz = [1, 2.5, -3]").unwrap();
        assert_eq!(pose.xyz.0, [1.0, 2.5, -3.0]);
        for bad in ["xyz = [1, 2, 3, 4]", "xyz = [1, 2]", "xyz = []"] {
            let error = toml::from_str::<Pose>(bad).err().unwrap().to_string();
            assert!(error.contains("an array of 3 values"), "{bad}: {error}");
        }
    }

    #[test]
    fn nested_arrays_check_every_level() {
        #[derive(serde::Deserialize)]
        struct R {
            rotation: ExactArray<ExactArray<f64, 3>, 3>,
        }
        let ok = "rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]";
        assert_eq!(
            toml::from_str::<R>(ok).unwrap().rotation.0[2].0,
            [0.0, 0.0, 1.0]
        );
        for bad in [
            "rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]",
            "rotation = [[1, 0, 0, 0], [0, 1, 0], [0, 0, 1]]",
        ] {
            assert!(toml::from_str::<R>(bad).is_err(), "{bad}");
        }
    }
}
