//! The C ABI of the plugin library (`hill_mujoco.h`): the functions `plugin.c` calls, and
//! Python through ctypes. This is the crate's only module with `unsafe`: every function
//! takes raw pointers from C, checks them for null, and turns a Rust panic into an error
//! return instead of unwinding into C.

#![allow(unsafe_code)]

use core::ffi::{CStr, c_char, c_int};
use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::LazyLock;
use std::sync::atomic::{AtomicI32, Ordering};

use crate::config::{ATTRIBUTES, Config};
use crate::instance::{Actuator, Instance};

/// The attribute names as C strings, in [`ATTRIBUTES`] order.
static ATTRIBUTE_NAMES: LazyLock<Vec<CString>> = LazyLock::new(|| {
    ATTRIBUTES.iter().map(|a| CString::new(*a).expect("attribute names have no NUL")).collect()
});

/// The slot MuJoCo registered the plugin in (−1: not registered).
static PLUGIN_SLOT: AtomicI32 = AtomicI32::new(-1);

/// The columns of an instance as `hill_mujoco.h` declares them.
#[repr(C)]
#[derive(Debug)]
pub struct HillColumns {
    n: c_int,
    actuator: *const c_int,
    length: *mut f64,
    velocity: *mut f64,
    ctrl: *mut f64,
    l_ce: *mut f64,
    act: *mut f64,
    dot_l_ce: *const f64,
    dot_act: *const f64,
    f_mtc: *const f64,
    q: *const f64,
    flags: *const u8,
    limits: *const u8,
}

/// Return the number of configuration attributes.
#[unsafe(no_mangle)]
pub extern "C" fn hill_attribute_count() -> c_int {
    ATTRIBUTES.len() as c_int
}

/// Return attribute `i`'s name (a static NUL-terminated string), or null out of range.
#[unsafe(no_mangle)]
pub extern "C" fn hill_attribute_name(i: c_int) -> *const c_char {
    usize::try_from(i)
        .ok()
        .and_then(|i| ATTRIBUTE_NAMES.get(i))
        .map_or(core::ptr::null(), |s| s.as_ptr())
}

/// Return the `mjVERSION_HEADER` of the MuJoCo headers the library was compiled against.
#[unsafe(no_mangle)]
pub extern "C" fn hill_mujoco_header_version() -> c_int {
    crate::MUJOCO_HEADER_VERSION
}

/// Record the slot `mjp_registerPlugin` returned.
#[unsafe(no_mangle)]
pub extern "C" fn hill_set_plugin_slot(slot: c_int) {
    PLUGIN_SLOT.store(slot, Ordering::Relaxed);
}

/// Return the plugin's registered slot (`mjModel.plugin` of its instances), −1 if the
/// library did not register it (a MuJoCo of another version).
#[unsafe(no_mangle)]
pub extern "C" fn hill_plugin_slot() -> c_int {
    PLUGIN_SLOT.load(Ordering::Relaxed)
}

/// Write `message` into `err` (`size` bytes, NUL-terminated, truncated to fit).
///
/// # Safety
/// `err` is null or points to `size` writable bytes.
unsafe fn write_message(err: *mut c_char, size: c_int, message: &str) {
    let Ok(size) = usize::try_from(size) else { return };
    if err.is_null() || size == 0 {
        return;
    }
    let mut len = message.len().min(size - 1);
    while !message.is_char_boundary(len) {
        len -= 1;
    }
    // SAFETY: `err` has `size > len` writable bytes (the caller's contract).
    unsafe {
        core::ptr::copy_nonoverlapping(message.as_ptr(), err.cast::<u8>(), len);
        *err.add(len) = 0;
    }
}

/// Return `n` items at `ptr` as a slice (empty for `n == 0`).
///
/// # Safety
/// For `n > 0`, `ptr` points to `n` initialised items that outlive the slice.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> &'a [T] {
    if n == 0 || ptr.is_null() {
        return &[];
    }
    // SAFETY: the caller's contract.
    unsafe { core::slice::from_raw_parts(ptr, n) }
}

/// Build an instance (see `hill_mujoco.h`); null on failure with the message in `err`.
///
/// # Safety
/// `values` holds `nvalues` pointers, each null or a NUL-terminated string; `ids` and
/// `actdim` hold `n` entries and `user` `n * nuser`; `err` has `err_size` bytes; `bad` is
/// null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_new(
    values: *const *const c_char,
    nvalues: c_int,
    n: c_int,
    ids: *const c_int,
    actdim: *const c_int,
    user: *const f64,
    nuser: c_int,
    err: *mut c_char,
    err_size: c_int,
    bad: *mut c_int,
) -> *mut Instance {
    let (n, nuser) = (usize::try_from(n).unwrap_or(0), usize::try_from(nuser).unwrap_or(0));
    // SAFETY: the caller's contract on `values`, `ids`, `actdim` and `user`.
    let (values, ids, actdim, user) = unsafe {
        (
            slice(values, usize::try_from(nvalues).unwrap_or(0)),
            slice(ids, n),
            slice(actdim, n),
            slice(user, n * nuser),
        )
    };
    let built = catch_unwind(AssertUnwindSafe(|| {
        let texts: Vec<Option<&str>> = values
            .iter()
            .map(|&p| {
                // SAFETY: each entry is null or a NUL-terminated string (the contract).
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("\u{fffd}"))
            })
            .collect();
        let config = Config::parse(&texts).map_err(|e| (-1, e.to_string()))?;
        let actuators: Vec<Actuator<'_>> = (0..n)
            .map(|k| Actuator {
                id: ids[k],
                actdim: actdim[k],
                user: &user[k * nuser..(k + 1) * nuser],
            })
            .collect();
        Instance::new(&config, &actuators)
            .map_err(|e| (e.index.map_or(-1, |i| i as c_int), e.error.to_string()))
    }));
    let (index, message) = match built {
        Ok(Ok(instance)) => return Box::into_raw(Box::new(instance)),
        Ok(Err(e)) => e,
        Err(_) => {
            (-1, "internal error: the plugin panicked while building the instance".to_string())
        }
    };
    // SAFETY: the caller's contract on `err`, `err_size` and `bad`.
    unsafe {
        write_message(err, err_size, &message);
        if !bad.is_null() {
            *bad = index;
        }
    }
    core::ptr::null_mut()
}

/// Free an instance built by [`hill_instance_new`] (null is ignored).
///
/// # Safety
/// `instance` is null or came from [`hill_instance_new`] and is not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_free(instance: *mut Instance) {
    if !instance.is_null() {
        // SAFETY: the pointer came from `Box::into_raw` and is freed once (the contract).
        drop(unsafe { Box::from_raw(instance) });
    }
}

/// Zero the columns of an instance.
///
/// # Safety
/// `instance` is null or a live instance not used elsewhere during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_reset(instance: *mut Instance) {
    // SAFETY: the caller's contract.
    if let Some(instance) = unsafe { instance.as_mut() } {
        instance.reset();
    }
}

/// Copy the columns of `src` into `dest`.
///
/// # Safety
/// Both are null or distinct live instances of the same model.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_copy(dest: *mut Instance, src: *const Instance) {
    // SAFETY: the caller's contract.
    if let (Some(dest), Some(src)) = unsafe { (dest.as_mut(), src.as_ref()) }
        && dest.len() == src.len()
    {
        dest.copy_columns_from(src);
    }
}

/// Return the columns of an instance (all null and `n = 0` for a null instance).
///
/// # Safety
/// `instance` is null or a live instance; the pointers are valid while it lives.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_columns(instance: *mut Instance) -> HillColumns {
    // SAFETY: the caller's contract.
    let Some(instance) = (unsafe { instance.as_mut() }) else {
        return HillColumns {
            n: 0,
            actuator: core::ptr::null(),
            length: core::ptr::null_mut(),
            velocity: core::ptr::null_mut(),
            ctrl: core::ptr::null_mut(),
            l_ce: core::ptr::null_mut(),
            act: core::ptr::null_mut(),
            dot_l_ce: core::ptr::null(),
            dot_act: core::ptr::null(),
            f_mtc: core::ptr::null(),
            q: core::ptr::null(),
            flags: core::ptr::null(),
            limits: core::ptr::null(),
        };
    };
    let c = &mut instance.columns;
    HillColumns {
        n: c.actuator.len() as c_int,
        actuator: c.actuator.as_ptr(),
        length: c.length.as_mut_ptr(),
        velocity: c.velocity.as_mut_ptr(),
        ctrl: c.ctrl.as_mut_ptr(),
        l_ce: c.l_ce.as_mut_ptr(),
        act: c.act.as_mut_ptr(),
        dot_l_ce: c.dot_l_ce.as_ptr(),
        dot_act: c.dot_act.as_ptr(),
        f_mtc: c.f_mtc.as_ptr(),
        q: c.q.as_ptr(),
        flags: c.flags.as_ptr(),
        limits: c.limits.as_ptr(),
    }
}

/// Advance every muscle of an instance over `dt` seconds; 0, or −1 with the message.
///
/// # Safety
/// `instance` is a live instance not used elsewhere during the call; `err` has
/// `err_size` bytes; `bad` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hill_instance_step(
    instance: *mut Instance,
    dt: f64,
    err: *mut c_char,
    err_size: c_int,
    bad: *mut c_int,
) -> c_int {
    // SAFETY: the caller's contract.
    let Some(instance) = (unsafe { instance.as_mut() }) else {
        // SAFETY: the caller's contract on `err`.
        unsafe { write_message(err, err_size, "internal error: no instance") };
        return -1;
    };
    let stepped = catch_unwind(AssertUnwindSafe(|| instance.step(dt)));
    let (index, message) = match stepped {
        Ok(Ok(())) => return 0,
        Ok(Err(e)) => (e.index as c_int, e.error.to_string()),
        Err(_) => (-1, "internal error: the plugin panicked during a step".to_string()),
    };
    // SAFETY: the caller's contract on `err`, `err_size` and `bad`.
    unsafe {
        write_message(err, err_size, &message);
        if !bad.is_null() {
            *bad = index;
        }
    }
    -1
}
