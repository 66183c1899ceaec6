//! The queries on PROJ's database and objects that the geoid-model search
//! and the CRS checks need: candidate operations, PROJ strings, areas of
//! use, grids, ellipsoids.

use std::os::raw::{c_char, c_int};
use std::ptr;

use proj_sys as sys;

use super::{text, Context, Obj};

impl Context {
    /// Every operation PROJ knows from `source` to `target` whose area of use
    /// meets `area` (west, south, east, north degrees; None: anywhere),
    /// grids present or not, best first by PROJ's own ranking.
    pub(crate) fn operations(
        &self,
        source: &Obj,
        target: &Obj,
        area: Option<[f64; 4]>,
    ) -> Result<Vec<Obj>, String> {
        self.reset();
        // SAFETY: a live context; a null authority means any.
        let factory = unsafe { sys::proj_create_operation_factory_context(self.ptr, ptr::null()) };
        if factory.is_null() {
            return Err(self.reason("PROJ could not search its database"));
        }
        // SAFETY: `factory` is live until destroyed at the end of this block;
        // the list is read then destroyed; each listed object is owned.
        unsafe {
            sys::proj_operation_factory_context_set_grid_availability_use(
                self.ptr,
                factory,
                sys::PROJ_GRID_AVAILABILITY_USE_PROJ_GRID_AVAILABILITY_IGNORED,
            );
            sys::proj_operation_factory_context_set_spatial_criterion(
                self.ptr,
                factory,
                sys::PROJ_SPATIAL_CRITERION_PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION,
            );
            if let Some([w, s, e, n]) = area {
                sys::proj_operation_factory_context_set_area_of_interest(
                    self.ptr, factory, w, s, e, n,
                );
            }
            let list = sys::proj_create_operations(self.ptr, source.0, target.0, factory);
            sys::proj_operation_factory_context_destroy(factory);
            if list.is_null() {
                return Err(self.reason("PROJ found no operation"));
            }
            let count = sys::proj_list_get_count(list);
            let ops = (0..count)
                .filter_map(|i| self.own(sys::proj_list_get(self.ptr, list, i)))
                .collect();
            sys::proj_list_destroy(list);
            Ok(ops)
        }
    }

    /// The object's PROJ string (PROJ 5 style), None where PROJ cannot
    /// write one.
    pub(crate) fn proj_string(&self, obj: &Obj) -> Option<String> {
        // SAFETY: a live context and an object made in it; the string is
        // copied at once.
        let p = unsafe {
            sys::proj_as_proj_string(
                self.ptr,
                obj.0,
                sys::PJ_PROJ_STRING_TYPE_PJ_PROJ_5,
                ptr::null(),
            )
        };
        (!p.is_null()).then(|| text(p))
    }

    /// The object's area of use, (west, south, east, north) degrees.
    pub(crate) fn area_of_use(&self, obj: &Obj) -> Option<[f64; 4]> {
        let (mut w, mut s, mut e, mut n) = (0.0, 0.0, 0.0, 0.0);
        // SAFETY: a live context, an object made in it, four out-parameters;
        // the name is not asked for.
        let ok = unsafe {
            sys::proj_get_area_of_use(
                self.ptr,
                obj.0,
                &mut w,
                &mut s,
                &mut e,
                &mut n,
                ptr::null_mut(),
            )
        };
        // PROJ reports an unknown bound as -1000.
        (ok != 0 && w > -1000.0 && s > -1000.0).then_some([w, s, e, n])
    }

    /// The grids an operation uses: (PROJ's file name, found).
    pub(crate) fn grids(&self, op: &Obj) -> Vec<(String, bool)> {
        // SAFETY: a live context and an operation made in it.
        let count = unsafe { sys::proj_coordoperation_get_grid_used_count(self.ptr, op.0) };
        (0..count)
            .filter_map(|i| {
                let mut short: *const c_char = ptr::null();
                let mut available: c_int = 0;
                // SAFETY: index in range; PROJ accepts null for the
                // out-parameters not wanted; `short` is copied at once.
                let ok = unsafe {
                    sys::proj_coordoperation_get_grid_used(
                        self.ptr,
                        op.0,
                        i,
                        &mut short,
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                        &mut available,
                    )
                };
                (ok != 0).then(|| (text(short), available != 0))
            })
            .collect()
    }

    /// The ellipsoid of a CRS: (name, a metres, 1/f; 0 for a sphere).
    pub(crate) fn ellipsoid(&self, crs: &Obj) -> Option<(String, f64, f64)> {
        // SAFETY: a live context and a CRS made in it.
        let e = self.own(unsafe { sys::proj_get_ellipsoid(self.ptr, crs.0) })?;
        let (mut a, mut b, mut computed, mut inv_f) = (0.0, 0.0, 0, 0.0);
        // SAFETY: a live ellipsoid object and four out-parameters.
        let ok = unsafe {
            sys::proj_ellipsoid_get_parameters(
                self.ptr,
                e.0,
                &mut a,
                &mut b,
                &mut computed,
                &mut inv_f,
            )
        };
        (ok != 0).then(|| (e.name(), a, inv_f))
    }
}
