//! The road of the full model: a flat road or a drum, with a cleat of any profile.
//!
//! Road coordinates `(s, h)`: `s` runs along the base surface in the rolling direction (m),
//! `h` is the height above it (m). On the flat road `s = x` and `h = z` (ISO 8855, z up). On a
//! drum of radius `Rd` under the tire, `s = Rd·φ` with `φ` measured from the drum's top,
//! positive toward +x, and `h` is the distance from the drum axis minus `Rd`. A cleat raises
//! the surface by its profile height `p(s - s_cleat)`.

use crate::error::{Error, Result};

/// A cleat profile, sampled once into a height table.
#[derive(Clone, Debug, PartialEq)]
pub enum CleatShape {
    /// Rectangular: height × width, m.
    Rectangular {
        /// Height, m.
        height: f64,
        /// Width along the road, m.
        width: f64,
    },
    /// Semicircular, of the given radius, m.
    Semicircular {
        /// Radius, m.
        radius: f64,
    },
    /// Trapezoidal: height, top width and bottom width, m.
    Trapezoidal {
        /// Height, m.
        height: f64,
        /// Width of the flat top, m.
        top_width: f64,
        /// Width at the base, m (>= top width).
        bottom_width: f64,
    },
    /// A sampled profile: `(s, h)` points, s increasing, relative to the cleat position.
    Sampled(Vec<(f64, f64)>),
}

/// Sampling step of cleat profiles, m.
const PROFILE_STEP: f64 = 0.25e-3;

/// A cleat: a height table over `[s0, s1]` of the road coordinate, zero outside.
#[derive(Clone, Debug, PartialEq)]
pub struct Cleat {
    s0: f64,
    step: f64,
    heights: Vec<f64>,
    max_height: f64,
}

impl Cleat {
    /// Samples a cleat shape centred at road coordinate `position` (m).
    ///
    /// # Errors
    /// A non-positive or non-finite dimension, or a sampled profile that is not increasing.
    pub fn new(shape: &CleatShape, position: f64) -> Result<Self> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(Error::option(
                    "--cleat",
                    format!("{name} = {v} must be finite and > 0"),
                ))
            }
        };
        let (half, f): (f64, Box<dyn Fn(f64) -> f64>) = match shape {
            CleatShape::Rectangular { height, width } => {
                let (h, w) = (pos("height", *height)?, pos("width", *width)?);
                (0.5 * w, Box::new(move |_x: f64| h))
            }
            CleatShape::Semicircular { radius } => {
                let r = pos("radius", *radius)?;
                (r, Box::new(move |x: f64| (r * r - x * x).max(0.0).sqrt()))
            }
            CleatShape::Trapezoidal {
                height,
                top_width,
                bottom_width,
            } => {
                let h = pos("height", *height)?;
                let bt = 0.5 * pos("top width", *top_width)?;
                let bb = 0.5 * pos("bottom width", *bottom_width)?;
                if bb < bt {
                    return Err(Error::option(
                        "--cleat",
                        "the bottom width must be >= the top width",
                    ));
                }
                (
                    bb,
                    Box::new(move |x: f64| {
                        let a = x.abs();
                        if a <= bt {
                            h
                        } else if bb > bt {
                            h * ((bb - a) / (bb - bt)).max(0.0)
                        } else {
                            0.0
                        }
                    }),
                )
            }
            CleatShape::Sampled(points) => {
                if points.len() < 2 {
                    return Err(Error::option(
                        "--cleat",
                        "a sampled profile needs at least two points",
                    ));
                }
                if points
                    .windows(2)
                    .any(|w| w[1].0.is_nan() || w[1].0 <= w[0].0)
                    || points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite()))
                {
                    return Err(Error::option(
                        "--cleat",
                        "sampled profile: s must increase and all values be finite",
                    ));
                }
                let pts = points.clone();
                let s0 = pts[0].0;
                let s1 = pts[pts.len() - 1].0;
                let n = ((s1 - s0) / PROFILE_STEP).ceil() as usize + 1;
                let mut heights = Vec::with_capacity(n);
                let mut k = 0;
                for i in 0..n {
                    let s = s0 + i as f64 * PROFILE_STEP;
                    while k + 2 < pts.len() && pts[k + 1].0 < s {
                        k += 1;
                    }
                    let (a, b) = (pts[k], pts[k + 1]);
                    let t = ((s - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
                    heights.push(a.1 + t * (b.1 - a.1));
                }
                let max_height = heights.iter().copied().fold(0.0, f64::max);
                return Ok(Self {
                    s0: position + s0,
                    step: PROFILE_STEP,
                    heights,
                    max_height,
                });
            }
        };
        // Sample with a zero sample beyond each end, so that steep sides stay steep.
        let n = (2.0 * half / PROFILE_STEP).ceil() as usize + 1;
        let mut heights = Vec::with_capacity(n + 2);
        heights.push(0.0);
        for i in 0..n {
            let x = -half + (i as f64) * (2.0 * half) / ((n - 1).max(1) as f64);
            heights.push(f(x.clamp(-half, half)));
        }
        heights.push(0.0);
        let step = 2.0 * half / ((n - 1).max(1) as f64);
        let max_height = heights.iter().copied().fold(0.0, f64::max);
        Ok(Self {
            s0: position - half - step,
            step,
            heights,
            max_height,
        })
    }

    /// Height at road coordinate `s`, m (linear interpolation, zero outside).
    #[must_use]
    pub fn height(&self, s: f64) -> f64 {
        let u = (s - self.s0) / self.step;
        if u.is_nan() || u < 0.0 {
            return 0.0;
        }
        let i = u.floor() as usize;
        if i + 1 >= self.heights.len() {
            return 0.0;
        }
        let t = u - i as f64;
        self.heights[i] * (1.0 - t) + self.heights[i + 1] * t
    }

    /// The road-coordinate extent `[s0, s1]` of the cleat, m.
    #[must_use]
    pub fn extent(&self) -> (f64, f64) {
        (
            self.s0,
            self.s0 + self.step * (self.heights.len().saturating_sub(1)) as f64,
        )
    }

    /// The highest point, m.
    #[must_use]
    pub fn max_height(&self) -> f64 {
        self.max_height
    }

    /// The height table: start (m), step (m) and heights (m).
    #[must_use]
    pub fn samples(&self) -> (f64, f64, &[f64]) {
        (self.s0, self.step, &self.heights)
    }
}

/// The base surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// The plane z = 0.
    Flat,
    /// A drum of radius `radius` (m) whose axis is at `(0, -radius)`, so that its top is at the
    /// origin, turning at `angular_velocity` (rad/s, positive when its top moves in -x, as it
    /// must to drive a tire forward in the drum's frame).
    Drum {
        /// Radius, m.
        radius: f64,
        /// Angular velocity, rad/s.
        angular_velocity: f64,
    },
}

impl Surface {
    /// The drum's radius, m, or `None` on the flat road.
    #[must_use]
    pub const fn drum_radius(self) -> Option<f64> {
        match self {
            Self::Drum { radius, .. } => Some(radius),
            Self::Flat => None,
        }
    }
}

/// Where a ray from a tread element's base meets the road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray from the base to the surface, m (may be 0 when the base is
    /// already inside the road).
    pub distance: f64,
    /// Surface velocity at the hit, m/s (zero on a flat road).
    pub surface_velocity: [f64; 2],
}

/// A road: surface plus an optional cleat.
#[derive(Clone, Debug, PartialEq)]
pub struct Road {
    /// The base surface.
    pub surface: Surface,
    /// The cleat, if any.
    pub cleat: Option<Cleat>,
}

/// Samples along a ray for a rough surface.
const RAY_SAMPLES: usize = 8;
/// Bisection steps on a bracketed crossing.
const RAY_BISECTIONS: usize = 12;

impl Road {
    /// A flat road without cleat.
    #[must_use]
    pub fn flat() -> Self {
        Self {
            surface: Surface::Flat,
            cleat: None,
        }
    }

    /// Road coordinates `(s, h)` of a point at time `t` (the drum has turned by `ω·t`).
    #[must_use]
    pub fn local(&self, p: [f64; 2], t: f64) -> (f64, f64) {
        match self.surface {
            Surface::Flat => (p[0], p[1]),
            Surface::Drum {
                radius,
                angular_velocity,
            } => {
                let dx = p[0];
                let dz = p[1] + radius;
                let r = (dx * dx + dz * dz).sqrt();
                let phi = dx.atan2(dz);
                // Material coordinate on the drum: the surface moves in -x at the top.
                (radius * (phi + angular_velocity * t), r - radius)
            }
        }
    }

    /// Height of the point above the road surface (negative inside the road), m.
    #[must_use]
    pub fn clearance(&self, p: [f64; 2], t: f64) -> f64 {
        let (s, h) = self.local(p, t);
        h - self.cleat.as_ref().map_or(0.0, |c| c.height(s))
    }

    /// Velocity of the road surface at point `p`, m/s.
    #[must_use]
    pub fn surface_velocity(&self, p: [f64; 2]) -> [f64; 2] {
        match self.surface {
            Surface::Flat => [0.0, 0.0],
            Surface::Drum {
                radius,
                angular_velocity,
            } => {
                // Rotation about the drum axis (0, -radius), about +y by -ω (top moving -x).
                let rz = p[1] + radius;
                let rx = p[0];
                let w = -angular_velocity;
                [w * rz, -w * rx]
            }
        }
    }

    /// The largest height of the road above its base surface anywhere, m.
    #[must_use]
    pub fn max_height(&self) -> f64 {
        self.cleat.as_ref().map_or(0.0, Cleat::max_height)
    }

    /// Where the ray `b + s·n`, `0 <= s <= len`, first meets the road, if it does. `n` is a unit
    /// vector.
    #[must_use]
    pub fn ray_hit(&self, b: [f64; 2], n: [f64; 2], len: f64, t: f64) -> Option<Hit> {
        let tip = [b[0] + len * n[0], b[1] + len * n[1]];
        let (s_tip, h_tip) = self.local(tip, t);
        let (s_base, h_base) = self.local(b, t);
        let hmax = self.max_height();
        if h_tip > hmax && h_base > hmax {
            return None;
        }
        let rough = self.cleat.as_ref().is_some_and(|c| {
            let (c0, c1) = c.extent();
            s_tip.max(s_base) >= c0 && s_tip.min(s_base) <= c1
        });
        let distance = if !rough {
            // Smooth base surface: linear in s to first order along a short ray.
            if h_tip > 0.0 {
                return None;
            }
            if h_base <= 0.0 {
                0.0
            } else {
                len * h_base / (h_base - h_tip)
            }
        } else {
            let g = |s: f64| self.clearance([b[0] + s * n[0], b[1] + s * n[1]], t);
            let g0 = g(0.0);
            if g0 <= 0.0 {
                0.0
            } else {
                let mut prev = 0.0;
                let mut found = None;
                for k in 1..=RAY_SAMPLES {
                    let s = len * k as f64 / RAY_SAMPLES as f64;
                    if g(s) <= 0.0 {
                        found = Some((prev, s));
                        break;
                    }
                    prev = s;
                }
                let (mut lo, mut hi) = found?;
                for _ in 0..RAY_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    if g(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        };
        let p = [b[0] + distance * n[0], b[1] + distance * n[1]];
        Some(Hit {
            distance,
            surface_velocity: self.surface_velocity(p),
        })
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn cleat_heights() {
        let c = Cleat::new(
            &CleatShape::Rectangular {
                height: 0.014,
                width: 0.014,
            },
            0.5,
        )
        .unwrap();
        assert!((c.height(0.5) - 0.014).abs() < 1e-12);
        assert!((c.height(0.5 + 0.0069) - 0.014).abs() < 1e-12);
        assert_eq!(c.height(0.5 + 0.0075), 0.0);
        let s = Cleat::new(&CleatShape::Semicircular { radius: 0.01 }, 0.0).unwrap();
        assert!((s.height(0.0) - 0.01).abs() < 1e-6);
        assert!((s.height(0.006) - 0.008).abs() < 1e-4);
        let t = Cleat::new(
            &CleatShape::Trapezoidal {
                height: 0.01,
                top_width: 0.02,
                bottom_width: 0.04,
            },
            0.0,
        )
        .unwrap();
        assert!((t.height(0.015) - 0.005).abs() < 1e-4);
    }

    #[test]
    fn ray_on_flat_and_drum() {
        let road = Road::flat();
        let hit = road.ray_hit([0.0, 0.005], [0.0, -1.0], 0.02, 0.0).unwrap();
        assert!((hit.distance - 0.005).abs() < 1e-12);
        assert!(road.ray_hit([0.0, 0.03], [0.0, -1.0], 0.02, 0.0).is_none());
        let drum = Road {
            surface: Surface::Drum {
                radius: 1.0,
                angular_velocity: 2.0,
            },
            cleat: None,
        };
        let hit = drum.ray_hit([0.0, 0.005], [0.0, -1.0], 0.02, 0.0).unwrap();
        assert!((hit.distance - 0.005).abs() < 1e-9);
        // Top of the drum moves in -x at radius * omega.
        assert!((hit.surface_velocity[0] + 2.0 * (1.0 - 0.0)).abs() < 0.02);
    }

    #[test]
    fn ray_meets_cleat_side() {
        let road = Road {
            surface: Surface::Flat,
            cleat: Some(
                Cleat::new(
                    &CleatShape::Rectangular {
                        height: 0.014,
                        width: 0.014,
                    },
                    0.0,
                )
                .unwrap(),
            ),
        };
        // A ray pointing down-forward from above the road, just before the cleat's front face.
        let n = [0.6, -0.8];
        let hit = road.ray_hit([-0.015, 0.012], n, 0.02, 0.0).unwrap();
        let p = [-0.015 + hit.distance * n[0], 0.012 + hit.distance * n[1]];
        assert!((p[0] + 0.007).abs() < 0.001, "{p:?}");
    }
}
