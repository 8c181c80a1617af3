//! What a run hands over of its refinement patches: where each lies and its fine fields
//! and peak fields, beside the base grid's (issue 29).

use super::RunOf;
use crate::run::patches::PatchGeometry;
use crate::run::report::PeakReport;
use crate::run::report::{FieldPatch, PeakPatch};
use crate::solver::Real;

impl<R: Real> RunOf<R> {
    /// The peak fields so far, in SI units, with each refinement patch's on its fine cells.
    pub fn peaks(&self) -> PeakReport {
        let rho = self.solver.config().material.bulk_density_kg_m3;
        let mut report = PeakReport::of(&self.solver.peaks(), rho);
        report.patches = self
            .patch_geometry()
            .into_iter()
            .enumerate()
            .filter_map(|(p, geometry)| {
                let peaks = self.solver.patch_peaks(p)?;
                let solid = self.solver.patch_fields(p)?.solid;
                let peaks = PeakReport::of(&peaks, rho);
                Some(PeakPatch {
                    geometry,
                    peaks,
                    solid,
                })
            })
            .collect();
        report
    }

    /// Where each refinement patch lies (empty on a uniform grid).
    pub fn patch_geometry(&self) -> Vec<PatchGeometry> {
        let domain = &self.scenario.domain;
        let rects = self.solver.refinement_patches();
        rects
            .into_iter()
            .map(|r| PatchGeometry::of(r, domain))
            .collect()
    }

    /// The current fields on each refinement patch's fine cells (empty on a uniform grid).
    pub fn field_patches(&self) -> Vec<FieldPatch> {
        let geometry = self.patch_geometry().into_iter().enumerate();
        geometry
            .filter_map(|(p, geometry)| {
                let fields = self.solver.patch_fields(p)?;
                Some(FieldPatch { geometry, fields })
            })
            .collect()
    }
}
