//! The paper's evaluation of a recording, frame by frame: colour correction (paper Eq. 13), the
//! shadowgraph contour with subpixel edges, its centre and symmetry axis, the glare points in
//! each light's channel with their order attributed from the rig's prediction, Δ per light
//! (paper Fig. 14b), (A, φ) from the ellipsoid inverse, and flags.
//!
//! - **Correction.** `l = C·I` per pixel by the colour module's [`crate::imaging::Corrector`],
//!   C the inverse of the column-normalised transfer matrix (`--matrix`, or the scene's ASC
//!   matrix [`crate::render::scene_transfer_matrix`]): each light's image in the counts of its
//!   brightest channel. Frames are read by [`crate::imaging::Recording`]: PNG and TIFF, 8- or
//!   16-bit RGB, every page of a multi-page TIFF.
//! - **Contour** ([`contour::silhouette`]): marching squares on the backlight's image at half
//!   the clear background (the median of the frame border); the closed contour of largest
//!   area. Axis = centre of the horizontal extent, from parabolas fitted at the extremes. On a
//!   sessile scene ([`contour::silhouette_on_substrate`]) the substrate's shadow edge is found
//!   first (dark length of the columns beside the drop) and the cap's contour traced above it;
//!   the orders are then predicted on the cap's sphere.
//! - **Glare points** ([`spots::find_spots`]): in each lateral light's image, within the
//!   silhouette grown by 4 px, connected pixels above max(8σ, 3 % of the maximum), σ the MAD
//!   noise; centre = centroid above 10 % of the spot's peak. The backlight's p = 1 spot: the
//!   bright region inside the silhouette.
//! - **Orders.** The rig's prediction for a sphere of the contour's size (geometrical optics
//!   at each light's scattering angle, positions w·ê relative to the contour centre): the
//!   brightest spot is the brightest predicted order (p = 0 for the paper's lateral lights),
//!   the others the nearest prediction within 12 % of the radius.
//! - **Shape** ([`shape::ShapeInverse`]): the ellipsoid module's inverse on Δ and heights.
//! - **Flags**: `no_drop`, `drop_cut_by_border`, `no_glare_point:<light>`,
//!   `clipped_glare_point:<light>`, `more_glare_points_than_predicted:<light>` (a non-convex
//!   interface, paper section 4.4), `unattributed_glare_point:<light>`,
//!   `clipping_crosstalk:<light>` (a clipped glare point of another light left a residue in this
//!   light's corrected image — clipped pixels break the correction; the residue is dropped),
//!   `shape_does_not_fit` (the inverse's residual exceeds the pixel error: not an ellipsoid),
//!   `ambiguous_shape` (several (A, φ) fit, or φ is undefined), `no_shape` (the inverse
//!   had no two Δ, or failed), `unreadable` (the file could not be read: its row carries the
//!   error and the other frames go on).

pub mod contour;
mod frame;
pub mod overlay;
mod report;
mod sequence;
pub mod shape;
pub mod spots;

pub use frame::{
    corrected_planes, measure_frame, FrameMeasurement, MeasureSetup, MeasuredPoint, ShapeEstimate,
};
pub use report::{MeasureModel, JSON_FILE};
pub use sequence::{measure_recording, MeasureReport, CSV_FILE};
