//! A study's progress and the time it still needs, from its members: what the study's status
//! document (`GET /studies/{id}`) shows.

/// What a study's progress reads of one member.
#[derive(Debug, Clone, Copy)]
pub struct MemberProgress<'a> {
    /// The member job's status (`accepted`, `running`, `successful`, `failed`, `dismissed`).
    pub status: &'a str,
    /// Its own progress, 0–100.
    pub percent: f64,
    /// When it started and finished (RFC 3339), if it did.
    pub started: Option<&'a str>,
    pub finished: Option<&'a str>,
    /// Its result was reused from an identical member: it took no solving time.
    pub reused: bool,
}

impl MemberProgress<'_> {
    /// The share of this member still to run, for the ETA: 1 queued, the rest of a running
    /// one, 0 done.
    fn left(&self) -> f64 {
        match self.status {
            "accepted" => 1.0,
            "running" => 1.0 - self.percent.clamp(0.0, 100.0) / 100.0,
            _ => 0.0,
        }
    }
}

/// The study's progress (0–100): the mean of its members' own, a finished one counting 100
/// (a queued one its progress so far: a requeued member keeps what its checkpoint holds).
pub fn percent(members: &[MemberProgress]) -> f64 {
    let n = members.len().max(1) as f64;
    let own = |m: &MemberProgress| match m.status {
        "accepted" | "running" => m.percent.clamp(0.0, 100.0),
        _ => 100.0,
    };
    members.iter().map(own).sum::<f64>() / n
}

/// Remaining wall time (s): the members still to run times the mean wall time of those that
/// ran here (reused ones took none), less the running members' progress; `None` before any
/// finished, 0 when nothing is left.
pub fn eta_s(members: &[MemberProgress]) -> Option<f64> {
    let walls: Vec<f64> = members
        .iter()
        .filter(|m| m.status == "successful" && !m.reused)
        .filter_map(|m| Some(seconds_between(m.started?, m.finished?)))
        .collect();
    let left: f64 = members.iter().map(MemberProgress::left).sum();
    if left == 0.0 {
        return Some(0.0);
    }
    (!walls.is_empty()).then(|| left * walls.iter().sum::<f64>() / walls.len() as f64)
}

fn seconds_between(a: &str, b: &str) -> f64 {
    let parse = |s: &str| chrono::DateTime::parse_from_rfc3339(s).ok();
    match (parse(a), parse(b)) {
        (Some(a), Some(b)) => (b - a).num_microseconds().unwrap_or(0) as f64 * 1e-6,
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn member<'a>(
        status: &'a str,
        percent: f64,
        ran: Option<(&'a str, &'a str)>,
    ) -> MemberProgress<'a> {
        MemberProgress {
            status,
            percent,
            started: ran.map(|r| r.0),
            finished: ran.map(|r| r.1),
            reused: false,
        }
    }

    /// Two members took 10 s and 20 s: 15 s each on average; one and a half are left.
    #[test]
    fn eta_is_the_work_left_at_the_mean_wall_time() {
        let members = [
            member(
                "successful",
                100.0,
                Some(("2026-01-01T00:00:00Z", "2026-01-01T00:00:10Z")),
            ),
            member(
                "successful",
                100.0,
                Some(("2026-01-01T00:00:10Z", "2026-01-01T00:00:30Z")),
            ),
            member("running", 50.0, None),
            member("accepted", 0.0, None),
        ];
        assert_eq!(eta_s(&members), Some(1.5 * 15.0));
        assert_eq!(percent(&members), (100.0 + 100.0 + 50.0) / 4.0);
        let mut reused = members;
        reused[1].reused = true;
        assert_eq!(
            eta_s(&reused),
            Some(1.5 * 10.0),
            "a reused member took no time"
        );
        assert_eq!(eta_s(&members[2..]), None, "nothing finished yet");
        assert_eq!(eta_s(&members[..2]), Some(0.0));
    }
}
