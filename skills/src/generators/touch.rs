//! Meeting the item slowly: a knife skill's path descends no faster than a touch speed near
//! the height where its demonstration first touched, until the tool has touched.

/// The slowed last stretch of a skill's descent onto an item.
///
/// A demonstration slows down just before its contact (the shipped cuts meet their item at
/// 3 mm/s), but an item's top is known to a few millimetres only: one higher than assumed is
/// met during the fast descent before it (a 12 cm squash's rind at 6–10 cm/s, a 20 N spike
/// in one 10 ms tick, which stops the arm). Within `zone` above the demonstrated contact
/// height the path is slowed in time (not clamped, so it does not run ahead of the tool)
/// until it descends at `speed` at most; the first touch ends the slowing.
///
/// Model: the impact of the arm's reflected mass m on a surface of stiffness k peaks at
/// v·√(k·m), so the spike scales with the speed of the touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// Height above the demonstrated contact below which the descent is slowed, m.
    pub zone: f64,
    /// Fastest descent there, m/s.
    pub speed: f64,
}

impl Default for Touch {
    fn default() -> Self {
        Touch {
            zone: 0.01,
            speed: 0.01,
        }
    }
}

impl Touch {
    /// The share of its speed the path keeps at `height` m above the demonstrated contact,
    /// descending at `descent` m/s (positive down).
    pub fn share(&self, height: f64, descent: f64) -> f64 {
        if height < self.zone && descent > self.speed {
            self.speed / descent
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_fast_descent_inside_the_zone_is_slowed_to_the_touch_speed() {
        let t = Touch::default();
        assert_eq!(t.share(0.02, 0.1), 1.0);
        assert_eq!(t.share(0.005, 0.005), 1.0);
        assert_eq!(t.share(0.005, -0.1), 1.0);
        assert!((t.share(0.005, 0.04) * 0.04 - t.speed).abs() < 1e-12);
    }
}
