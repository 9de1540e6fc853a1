//! Frame parameters and their schedules over a sequence (`--frames N`).

use crate::error::{GlareError, Result};
use crate::geometry::LightPosition;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};

/// What changes from frame to frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameParams {
    /// Aspect ratio A = |f1|/|f2| ≥ 1 (paper Eq. 16); 1 renders the sphere with full Mie images.
    pub aspect: f64,
    /// Rotation φ of f1 about the vertical, degrees (0: f1 toward the camera).
    pub rotation_deg: f64,
    /// Drop diameter 2|f2|, mm.
    pub diameter_mm: f64,
    /// Each lateral light's name and position, in the scene's order.
    pub lights: Vec<(String, LightPosition)>,
}

impl FrameParams {
    /// The scene's own drop and lights, a sphere.
    pub fn of_scene(scene: &Scene) -> Self {
        FrameParams {
            aspect: 1.0,
            rotation_deg: 0.0,
            diameter_mm: scene.droplet.diameter_mm,
            lights: scene
                .lights
                .iter()
                .map(|l| (l.name.clone(), l.position()))
                .collect(),
        }
    }

    /// Checks A ∈ [1, 10], φ finite, diameter > 0 and the lights' angles.
    pub fn validate(&self) -> Result<()> {
        if !(self.aspect.is_finite() && (1.0..=10.0).contains(&self.aspect)) {
            return Err(GlareError::invalid(
                "aspect",
                self.aspect,
                "an aspect ratio in [1, 10] (A = |f1|/|f2|, the longer horizontal axis first)",
            ));
        }
        crate::error::require_finite("rotation_deg", self.rotation_deg)?;
        crate::error::require_positive("diameter_mm", self.diameter_mm)?;
        for (name, light) in &self.lights {
            light.validate(&format!("light {name}"))?;
        }
        Ok(())
    }
}

/// A constant or a linear ramp over the frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ScheduleValue {
    Constant(f64),
    /// From the first frame's value to the last frame's, linearly.
    Ramp(f64, f64),
}

impl ScheduleValue {
    /// Parses `V` or `START:STOP`; `field` names the option in errors.
    pub fn parse(field: &str, text: &str) -> Result<Self> {
        let bad = || {
            GlareError::invalid(
                field,
                text,
                "a number V, or START:STOP for a linear ramp over the frames",
            )
        };
        let num = |s: &str| -> Result<f64> {
            let v: f64 = s.trim().parse().map_err(|_| bad())?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad())
            }
        };
        match text.split_once(':') {
            Some((a, b)) => Ok(ScheduleValue::Ramp(num(a)?, num(b)?)),
            None => Ok(ScheduleValue::Constant(num(text)?)),
        }
    }

    /// The value at frame `index` of `frames`.
    pub fn at(&self, index: usize, frames: usize) -> f64 {
        match *self {
            ScheduleValue::Constant(v) => v,
            ScheduleValue::Ramp(a, b) => {
                if frames <= 1 {
                    a
                } else {
                    a + (b - a) * index as f64 / (frames - 1) as f64
                }
            }
        }
    }
}

impl ScheduleValue {
    /// `NAME=V,…` or a bare `V` (for `*`, every lateral light), each `V` as in
    /// [`ScheduleValue::parse`].
    pub fn parse_per_light(field: &str, text: &str) -> Result<Vec<(String, ScheduleValue)>> {
        text.split(',')
            .map(|part| match part.split_once('=') {
                Some((name, v)) => Ok((name.trim().to_string(), Self::parse(field, v)?)),
                None => Ok(("*".to_string(), Self::parse(field, part)?)),
            })
            .collect()
    }
}

/// A schedule as the command line spells it (`--aspect 1:1.5`, `--azimuth-deg red=95:105`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ScheduleText<'a> {
    pub aspect: Option<&'a str>,
    pub rotation_deg: Option<&'a str>,
    pub diameter_mm: Option<&'a str>,
    pub azimuth_deg: Option<&'a str>,
    pub elevation_deg: Option<&'a str>,
}

/// The schedule of a sequence: unset entries keep the scene's value (a sphere, φ = 0).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    pub frames: usize,
    pub aspect: Option<ScheduleValue>,
    pub rotation_deg: Option<ScheduleValue>,
    pub diameter_mm: Option<ScheduleValue>,
    /// (light name or `*` for every lateral light, azimuth θ schedule)
    pub azimuth_deg: Vec<(String, ScheduleValue)>,
    /// (light name or `*`, elevation Φ schedule)
    pub elevation_deg: Vec<(String, ScheduleValue)>,
}

/// Largest sequence `glare render` accepts.
pub const MAX_FRAMES: usize = 100_000;

impl Schedule {
    /// A schedule of `frames` frames from its text; errors name the options (`--aspect`, …).
    pub fn parse(frames: usize, text: &ScheduleText) -> Result<Self> {
        if frames == 0 {
            return Err(GlareError::invalid("--frames", 0, "at least 1 frame"));
        }
        let one =
            |field: &str, t: Option<&str>| t.map(|t| ScheduleValue::parse(field, t)).transpose();
        let each = |field: &str, t: Option<&str>| {
            t.map_or(Ok(Vec::new()), |t| ScheduleValue::parse_per_light(field, t))
        };
        Ok(Schedule {
            frames,
            aspect: one("--aspect", text.aspect)?,
            rotation_deg: one("--rotation-deg", text.rotation_deg)?,
            diameter_mm: one("--diameter-mm", text.diameter_mm)?,
            azimuth_deg: each("--azimuth-deg", text.azimuth_deg)?,
            elevation_deg: each("--elevation-deg", text.elevation_deg)?,
        })
    }

    /// The parameters of every frame; errors name the option and the frame.
    pub fn frames(&self, scene: &Scene) -> Result<Vec<FrameParams>> {
        let n = self.frames.max(1);
        if n > MAX_FRAMES {
            return Err(GlareError::invalid(
                "frames",
                n,
                format!("1..={MAX_FRAMES}"),
            ));
        }
        for (name, _) in self.azimuth_deg.iter().chain(&self.elevation_deg) {
            if name != "*" && !scene.lights.iter().any(|l| &l.name == name) {
                return Err(GlareError::invalid(
                    "light schedule",
                    name,
                    format!(
                        "`*` or the name of a lateral light of the scene ({})",
                        scene
                            .lights
                            .iter()
                            .map(|l| l.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        let base = FrameParams::of_scene(scene);
        (0..n)
            .map(|i| {
                let mut p = base.clone();
                if let Some(s) = self.aspect {
                    p.aspect = s.at(i, n);
                }
                if let Some(s) = self.rotation_deg {
                    p.rotation_deg = s.at(i, n);
                }
                if let Some(s) = self.diameter_mm {
                    p.diameter_mm = s.at(i, n);
                }
                for (name, light) in &mut p.lights {
                    for (target, s) in &self.azimuth_deg {
                        if target == "*" || target == name {
                            light.azimuth_deg = s.at(i, n);
                        }
                    }
                    for (target, s) in &self.elevation_deg {
                        if target == "*" || target == name {
                            light.elevation_deg = s.at(i, n);
                        }
                    }
                }
                p.validate().map_err(|e| match e {
                    GlareError::InvalidInput {
                        field,
                        value,
                        allowed,
                    } => GlareError::InvalidInput {
                        field: format!("frame {i}: {field}"),
                        value,
                        allowed,
                    },
                    other => other,
                })?;
                Ok(p)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramps_and_errors() {
        assert_eq!(
            ScheduleValue::parse("aspect", "1:1.4").unwrap(),
            ScheduleValue::Ramp(1.0, 1.4)
        );
        let s = ScheduleValue::Ramp(0.0, 180.0);
        assert_eq!(s.at(0, 5), 0.0);
        assert_eq!(s.at(4, 5), 180.0);
        assert_eq!(s.at(2, 5), 90.0);
        assert_eq!(s.at(0, 1), 0.0);
        let msg = ScheduleValue::parse("--aspect", "big")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("--aspect") && msg.contains("START:STOP"),
            "{msg}"
        );
        let scene = Scene::paper_rig();
        let schedule = Schedule {
            frames: 3,
            aspect: Some(ScheduleValue::Ramp(1.0, 1.4)),
            azimuth_deg: vec![("red".into(), ScheduleValue::Ramp(95.0, 105.0))],
            ..Default::default()
        };
        let frames = schedule.frames(&scene).unwrap();
        assert_eq!(frames.len(), 3);
        assert!((frames[1].aspect - 1.2).abs() < 1e-12);
        assert_eq!(frames[2].lights[0].1.azimuth_deg, 105.0);
        assert_eq!(frames[2].lights[1].1.azimuth_deg, 95.0);
        let bad = Schedule {
            frames: 2,
            aspect: Some(ScheduleValue::Ramp(1.0, 0.5)),
            ..Default::default()
        };
        let msg = bad.frames(&scene).unwrap_err().to_string();
        assert!(msg.contains("frame 1") && msg.contains("aspect"), "{msg}");
        let bad = Schedule {
            frames: 2,
            azimuth_deg: vec![("violet".into(), ScheduleValue::Constant(90.0))],
            ..Default::default()
        };
        assert!(bad
            .frames(&scene)
            .unwrap_err()
            .to_string()
            .contains("violet"));
    }
}
