//! Owned PROJ handles (a context and the objects made in it) and the few C
//! calls the crate makes, each behind a safe function.
//!
//! Every PROJ object is made in, and used only with, the context of the
//! [`crate::Crs`] that owns both; the objects are dropped before the context
//! (field order in `Crs`).

use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::ptr;

use proj_sys as sys;

mod query;

/// PROJ's error messages of one context, collected by its log function
/// (instead of PROJ printing them on stderr).
type Log = RefCell<Vec<String>>;

/// PROJ's log callback: keeps the message for the error this crate reports.
unsafe extern "C" fn collect_log(app_data: *mut c_void, _level: c_int, msg: *const c_char) {
    if app_data.is_null() || msg.is_null() {
        return;
    }
    // SAFETY: `app_data` is the `Log` boxed in the `Context` that installed
    // this callback, alive as long as the context; PROJ calls the callback
    // only from calls made on that context, on the thread making them.
    let log = unsafe { &*(app_data as *const Log) };
    // SAFETY: PROJ passes a NUL-terminated message valid during the call.
    let text = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    if let Ok(mut v) = log.try_borrow_mut() {
        v.push(text);
    }
}

/// Text from a C string PROJ owns (empty for null).
fn text(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: a non-null string from PROJ is NUL-terminated and valid until
    // the next call on the object or context it came from; it is copied here.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// A PROJ context with its own search path, network access off, and its
/// messages collected rather than printed.
pub(crate) struct Context {
    ptr: *mut sys::PJ_CONTEXT,
    log: Box<Log>,
}

impl Context {
    /// A context searching `search_path` (in order) for `proj.db` and grids.
    pub(crate) fn new(search_path: &[String]) -> Result<Context, String> {
        // SAFETY: no arguments; a null result is checked below.
        let ptr = unsafe { sys::proj_context_create() };
        if ptr.is_null() {
            return Err("PROJ could not create a context".to_string());
        }
        let ctx = Context {
            ptr,
            log: Box::new(RefCell::new(Vec::new())),
        };
        let data = &*ctx.log as *const Log as *mut c_void;
        // SAFETY: `ptr` is a live context; `data` points into the box the
        // context owns, which outlives every call on the context.
        unsafe {
            sys::proj_log_func(ptr, data, Some(collect_log));
            sys::proj_log_level(ptr, sys::PJ_LOG_LEVEL_PJ_LOG_ERROR);
            sys::proj_context_set_enable_network(ptr, 0);
        }
        let owned: Vec<CString> = search_path
            .iter()
            .map(|p| CString::new(p.as_str()).map_err(|_| format!("search path {p:?}: a NUL byte")))
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let count = c_int::try_from(ptrs.len()).map_err(|_| "too many search paths".to_string())?;
        // SAFETY: `ptrs` holds `count` NUL-terminated strings alive for the
        // call (PROJ copies them).
        unsafe { sys::proj_context_set_search_paths(ptr, count, ptrs.as_ptr()) };
        Ok(ctx)
    }

    pub(crate) fn ptr(&self) -> *mut sys::PJ_CONTEXT {
        self.ptr
    }

    /// Clears the collected messages.
    pub(crate) fn reset(&self) {
        if let Ok(mut v) = self.log.try_borrow_mut() {
            v.clear();
        }
    }

    /// PROJ's reason for the last failure on this context: its last logged
    /// message, else `fallback`.
    pub(crate) fn reason(&self, fallback: &str) -> String {
        let logged = self
            .log
            .try_borrow()
            .ok()
            .and_then(|v| v.last().cloned())
            .unwrap_or_default();
        if logged.is_empty() {
            fallback.to_string()
        } else {
            logged
        }
    }

    /// Wraps an object PROJ returned (None for null).
    pub(crate) fn own(&self, p: *mut sys::PJ) -> Option<Obj> {
        (!p.is_null()).then_some(Obj(p))
    }

    /// `proj_create`: a CRS or operation from any definition PROJ reads.
    pub(crate) fn create(&self, definition: &str) -> Result<Obj, String> {
        let c = CString::new(definition).map_err(|_| "a NUL byte in the definition".to_string())?;
        self.reset();
        // SAFETY: a live context and a NUL-terminated string.
        let p = unsafe { sys::proj_create(self.ptr, c.as_ptr()) };
        self.own(p)
            .ok_or_else(|| self.reason("PROJ does not know it"))
    }

    /// `proj_crs_get_geodetic_crs`.
    pub(crate) fn geodetic_crs(&self, crs: &Obj) -> Option<Obj> {
        // SAFETY: a live context and an object made in it.
        self.own(unsafe { sys::proj_crs_get_geodetic_crs(self.ptr, crs.0) })
    }

    /// `proj_crs_get_sub_crs`.
    pub(crate) fn sub_crs(&self, crs: &Obj, index: c_int) -> Option<Obj> {
        // SAFETY: a live context and an object made in it.
        self.own(unsafe { sys::proj_crs_get_sub_crs(self.ptr, crs.0, index) })
    }

    /// `proj_get_source_crs` (the base of a bound CRS).
    pub(crate) fn source_crs(&self, obj: &Obj) -> Option<Obj> {
        // SAFETY: a live context and an object made in it.
        self.own(unsafe { sys::proj_get_source_crs(self.ptr, obj.0) })
    }

    /// `proj_crs_demote_to_2D`.
    pub(crate) fn demote_to_2d(&self, crs: &Obj) -> Option<Obj> {
        // SAFETY: a live context and an object made in it; a null name keeps
        // the CRS's own.
        self.own(unsafe { sys::proj_crs_demote_to_2D(self.ptr, ptr::null(), crs.0) })
    }

    /// `proj_crs_promote_to_3D`.
    pub(crate) fn promote_to_3d(&self, crs: &Obj) -> Option<Obj> {
        // SAFETY: as `demote_to_2d`.
        self.own(unsafe { sys::proj_crs_promote_to_3D(self.ptr, ptr::null(), crs.0) })
    }

    /// `proj_create_compound_crs` of a horizontal and a vertical CRS.
    pub(crate) fn compound(&self, horizontal: &Obj, vertical: &Obj) -> Option<Obj> {
        let name = c"horizontal + vertical";
        // SAFETY: a live context, two objects made in it, a static name.
        self.own(unsafe {
            sys::proj_create_compound_crs(self.ptr, name.as_ptr(), horizontal.0, vertical.0)
        })
    }

    /// The operation PROJ chooses from `source` to `target`, with
    /// east-first (longitude, latitude / easting, northing) axis order.
    pub(crate) fn crs_to_crs(&self, source: &Obj, target: &Obj) -> Result<Obj, String> {
        self.reset();
        // SAFETY: a live context, two CRSs made in it, no area, no options.
        let op = unsafe {
            sys::proj_create_crs_to_crs_from_pj(
                self.ptr,
                source.0,
                target.0,
                ptr::null_mut(),
                ptr::null(),
            )
        };
        let op = self
            .own(op)
            .ok_or_else(|| self.reason("PROJ found no operation"))?;
        self.normalize(&op)
    }

    /// `proj_normalize_for_visualization`.
    pub(crate) fn normalize(&self, op: &Obj) -> Result<Obj, String> {
        self.reset();
        // SAFETY: a live context and an operation made in it.
        let p = unsafe { sys::proj_normalize_for_visualization(self.ptr, op.0) };
        self.own(p)
            .ok_or_else(|| self.reason("PROJ could not order its axes east first"))
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: the context is live and every object made in it was
        // dropped before (field order in `Crs`); the log box outlives this.
        unsafe { sys::proj_context_destroy(self.ptr) };
    }
}

/// An owned PROJ object (CRS, operation, ellipsoid).
pub(crate) struct Obj(*mut sys::PJ);

impl Obj {
    /// `proj_get_type`.
    pub(crate) fn kind(&self) -> sys::PJ_TYPE {
        // SAFETY: a live object.
        unsafe { sys::proj_get_type(self.0) }
    }

    /// `proj_pj_info`'s `has_inverse`.
    pub(crate) fn has_inverse(&self) -> bool {
        // SAFETY: a live object; the returned strings are not kept.
        let info = unsafe { sys::proj_pj_info(self.0) };
        info.has_inverse != 0
    }

    /// `proj_get_name` (empty when unnamed).
    pub(crate) fn name(&self) -> String {
        // SAFETY: a live object; the string is copied at once.
        text(unsafe { sys::proj_get_name(self.0) })
    }

    /// `proj_trans` of one 3-D coordinate; Err with PROJ's error text when
    /// PROJ sets an error or returns a non-finite value (HUGE_VAL).
    pub(crate) fn trans(
        &self,
        ctx: &Context,
        forward: bool,
        c: [f64; 3],
    ) -> Result<[f64; 3], String> {
        let dir = if forward {
            sys::PJ_DIRECTION_PJ_FWD
        } else {
            sys::PJ_DIRECTION_PJ_INV
        };
        ctx.reset();
        let input = sys::PJ_COORD {
            v: [c[0], c[1], c[2], f64::INFINITY],
        };
        // SAFETY: a live operation; every field of the union is four f64, so
        // reading `v` is sound whatever PROJ wrote.
        let (out, err) = unsafe {
            sys::proj_errno_reset(self.0);
            let out = sys::proj_trans(self.0, dir, input);
            (out.v, sys::proj_errno(self.0))
        };
        if err != 0 || !out[..3].iter().all(|v| v.is_finite()) {
            let msg = if err != 0 {
                // SAFETY: a live context; the string is copied at once.
                let p = unsafe { sys::proj_context_errno_string(ctx.ptr(), err) };
                text(p)
            } else {
                String::new()
            };
            return Err(if msg.is_empty() {
                ctx.reason("no finite result")
            } else {
                msg
            });
        }
        Ok([out[0], out[1], out[2]])
    }
}

impl Drop for Obj {
    fn drop(&mut self) {
        // SAFETY: a live object owned by this value alone.
        unsafe { sys::proj_destroy(self.0) };
    }
}

/// PROJ's default search path for `proj.db` and grids (`proj_info()`'s
/// `searchpath`: PROJ_DATA when set, else PROJ's user folder and the data
/// folder it was built with), split at the platform's separator (`;` on
/// Windows, `:` elsewhere).
pub(crate) fn default_search_path() -> Vec<String> {
    // SAFETY: `proj_info` takes no arguments; its strings are static in
    // PROJ and copied at once.
    let info = unsafe { sys::proj_info() };
    let sep = if cfg!(windows) { ';' } else { ':' };
    text(info.searchpath)
        .split(sep)
        .filter(|p| !p.is_empty())
        .map(str::to_string)
        .collect()
}

/// The PROJ library's version, "9.1.1".
pub(crate) fn version() -> String {
    // SAFETY: as `default_search_path`.
    let info = unsafe { sys::proj_info() };
    format!("{}.{}.{}", info.major, info.minor, info.patch)
}
