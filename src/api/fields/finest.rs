//! A stored field on the grid a download asks for (`?grid=`, issue 29): the base grid as
//! stored, or the uniform finest grid of a refined run composed on read from the base
//! arrays and each patch's ([`crate::run::patches::compose`], the composition the
//! diagnostics read); nothing composite is stored. Composing needs the whole field, so a
//! finest download of a refined run is encoded whole under a permit of
//! [`crate::api::fields::whole`] in every format; every other download streams as before.

use serde_json::{Value, json};

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::api::fields::query::GridChoice;
use crate::encodings::Grid;
use crate::run::PatchGeometry;
use crate::run::patches::compose;
use crate::scenario::DomainSpec;
use crate::storage::{BlobKind, FieldBlob, patch_field};

/// The patches a download of job `seq` composes: every stored patch for `finest`, none for
/// `base` (and none for a uniform run either way).
pub async fn layers(
    state: &AppState,
    seq: i64,
    choice: GridChoice,
) -> Result<Vec<PatchGeometry>, ApiError> {
    Ok(match choice {
        GridChoice::Base => Vec::new(),
        GridChoice::Finest => state.db().field_patches(seq).await?,
    })
}

/// The grid of a download of `domain`'s fields composed with `patches` (the stored base
/// grid of `rows` × `cols` when there are none; else each cell split ratio × ratio).
pub fn grid_of(
    domain: &DomainSpec,
    (rows, cols): (usize, usize),
    patches: &[PatchGeometry],
) -> Grid {
    let r = patches.first().map_or(1, |p| p.ratio);
    Grid::of_domain(r * rows, r * cols, domain.length_m, domain.width_m)
}

/// One stored array with each patch's of the download's grid, read but not yet decoded.
pub struct Layered {
    pub base: FieldBlob,
    pub patches: Vec<(PatchGeometry, FieldBlob)>,
}

impl Layered {
    /// Array `field` of `kind` of job `seq` and the same array of each of `patches`; `None`
    /// when one is not stored.
    pub async fn read(
        state: &AppState,
        seq: i64,
        (kind, field): (BlobKind, &str),
        patches: &[PatchGeometry],
    ) -> Result<Option<Layered>, ApiError> {
        let db = state.db();
        let Some(base) = db.field_blob(seq, kind, field).await? else {
            return Ok(None);
        };
        let mut layers = Vec::with_capacity(patches.len());
        for (k, g) in patches.iter().enumerate() {
            match db.field_blob(seq, kind, &patch_field(k, field)).await? {
                Some(blob) => layers.push((*g, blob)),
                None => return Ok(None),
            }
        }
        Ok(Some(Layered {
            base,
            patches: layers,
        }))
    }

    /// The stored grid's (rows, cols).
    pub fn base_shape(&self) -> (usize, usize) {
        (self.base.rows as usize, self.base.cols as usize)
    }

    /// The f32 values on the download's grid (CPU work: call it off the async threads).
    pub fn into_f32(self) -> Result<Vec<f32>, ApiError> {
        self.decoded(FieldBlob::into_f32)
    }

    /// The obstacle mask on the download's grid.
    pub fn into_mask(self) -> Result<Vec<bool>, ApiError> {
        self.decoded(FieldBlob::into_mask)
    }

    fn decoded<T: Copy>(
        self,
        decode: fn(FieldBlob) -> Result<Vec<T>, crate::storage::StorageError>,
    ) -> Result<Vec<T>, ApiError> {
        let (rows, cols) = self.base_shape();
        let base = decode(self.base)?;
        if self.patches.is_empty() {
            return Ok(base);
        }
        let mut patches = Vec::with_capacity(self.patches.len());
        for (g, blob) in self.patches {
            patches.push((g, decode(blob)?));
        }
        let views: Vec<(PatchGeometry, &[T])> = patches.iter().map(|(g, a)| (*g, &a[..])).collect();
        compose(cols, rows, &base, &views).ok_or_else(|| {
            ApiError::Internal(anyhow::anyhow!(
                "stored patches do not fit the {cols} × {rows} base grid"
            ))
        })
    }
}

/// The `patches` member of the field metadata: where each refinement patch's fine cells
/// lie, for a client to place the finest grid's (`docs/api.md`, Refined runs).
pub fn patches_json(patches: &[PatchGeometry]) -> Value {
    let list: Vec<Value> = patches
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let r = g.rect;
            let (cols, rows) = g.fine_cells();
            json!({
                "index": k,
                "base_cells": { "i0": r.i0, "j0": r.j0, "i1": r.i1, "j1": r.j1 },
                "ratio": g.ratio,
                "x0_m": g.x0_m,
                "y0_m": g.y0_m,
                "x1_m": g.x1_m(),
                "y1_m": g.y1_m(),
                "cells": [cols, rows],
                "dx_m": g.dx_m,
                "dy_m": g.dy_m,
            })
        })
        .collect();
    Value::Array(list)
}

/// The outline of each patch for a picture, [x0, y0, x1, y1] (m).
pub fn outlines(patches: &[PatchGeometry]) -> Vec<[f64; 4]> {
    patches
        .iter()
        .map(|g| [g.x0_m, g.y0_m, g.x1_m(), g.y1_m()])
        .collect()
}
