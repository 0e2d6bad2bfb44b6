//! The run's date, as the sweep's section states it.

use std::time::{SystemTime, UNIX_EPOCH};

/// `YYYY-MM-DD` of `now` in UTC (days from the epoch to the proleptic Gregorian calendar,
/// H. Hinnant's `civil_from_days`).
pub fn utc_date(now: SystemTime) -> String {
    let days = now
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() / 86_400)
        .unwrap_or(0) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn at(seconds: u64) -> SystemTime {
        UNIX_EPOCH + Duration::from_secs(seconds)
    }

    #[test]
    fn dates_from_the_epoch_across_leap_days_and_century_rules() {
        assert_eq!(utc_date(at(0)), "1970-01-01");
        assert_eq!(utc_date(at(86_399)), "1970-01-01");
        // 2000 is a leap year (divisible by 400): 2000-02-29 exists.
        assert_eq!(utc_date(at(951_782_400)), "2000-02-29");
        assert_eq!(utc_date(at(951_868_800)), "2000-03-01");
        assert_eq!(utc_date(at(1_798_761_600)), "2027-01-01");
        assert_eq!(utc_date(at(1_798_761_599)), "2026-12-31");
    }
}
