//! The Cranelift set-up: the host's instruction set (detected once), and one JIT module per
//! compiled set of tapes, owned by a [`CodeMemory`] that frees the module's executable memory
//! when the last program compiled into it is dropped.

use std::sync::{Mutex, OnceLock, PoisonError};

use cranelift_codegen::isa::OwnedTargetIsa;
use cranelift_codegen::settings::{self, Configurable};
use cranelift_jit::{JITBuilder, JITModule};

/// Cranelift's optimization level: `speed` (its e-graph rewrites never change a
/// floating-point value: no reassociation, no contraction into fused multiply-adds).
const OPT_LEVEL: &str = "speed";

/// The host's instruction set with this crate's flags, or why native code cannot be made
/// here (an unsupported host).
pub(super) fn isa() -> Result<OwnedTargetIsa, String> {
    static ISA: OnceLock<Result<OwnedTargetIsa, String>> = OnceLock::new();
    ISA.get_or_init(|| {
        let mut flags = settings::builder();
        let set = |flags: &mut settings::Builder, name: &str, value: &str| {
            flags
                .set(name, value)
                .map_err(|e| format!("cranelift flag {name}={value}: {e}"))
        };
        // Calls go through absolute addresses (see codegen.rs), which needs no relocation
        // range: not position-independent, no colocated library calls.
        set(&mut flags, "use_colocated_libcalls", "false")?;
        set(&mut flags, "is_pic", "false")?;
        set(&mut flags, "opt_level", OPT_LEVEL)?;
        // The code is generated from a checked tape, not from untrusted IR; verifying every
        // function would double the compile time.
        set(&mut flags, "enable_verifier", "false")?;
        let builder = cranelift_native::builder()
            .map_err(|e| format!("native code is not available on this host: {e}"))?;
        builder
            .finish(settings::Flags::new(flags))
            .map_err(|e| format!("native code is not available on this host: {e}"))
    })
    .clone()
}

/// A new, empty JIT module for the host.
pub(super) fn module() -> Result<JITModule, String> {
    let isa = isa()?;
    Ok(JITModule::new(JITBuilder::with_isa(
        isa,
        cranelift_module::default_libcall_names(),
    )))
}

/// The executable memory of one JIT module: freed when this is dropped, which happens when
/// the last native program holding it (an `Arc<CodeMemory>`) is, so no function of the
/// module can be called afterwards.
pub(crate) struct CodeMemory {
    module: Mutex<Option<JITModule>>,
}

impl CodeMemory {
    pub(super) fn new(module: JITModule) -> CodeMemory {
        CodeMemory {
            module: Mutex::new(Some(module)),
        }
    }
}

impl Drop for CodeMemory {
    fn drop(&mut self) {
        let module = self
            .module
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        if let Some(module) = module {
            // SAFETY: every function pointer into this module is held by a `NativeProgram`
            // together with an `Arc` of this `CodeMemory`; the last such `Arc` is being
            // dropped, so no pointer remains and none of the functions is running.
            unsafe { module.free_memory() }
        }
    }
}

impl std::fmt::Debug for CodeMemory {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("CodeMemory")
    }
}
