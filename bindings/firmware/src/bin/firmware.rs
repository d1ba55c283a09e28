//! The f32 FTUO-ISMC loop of Section 5.3 as Cortex-M4F firmware (QEMU
//! mps2-an386, semihosting output), and the same loop on the host.
//!
//! Both print one line per `PRINT_EVERY` (5) samples (index, τ, ‖η_e‖∞) for
//! [`SAMPLES`] samples of the closed loop, then one line (`r`, index, τ) per
//! sample of the corpus case the law replays open loop; CI compares the two
//! outputs with each other and with the Rust f64 results (`check_f64.py`). The firmware then prints
//! what it measured of itself, each line starting with `#`:
//! - the stack one law step uses (the stack painted, one step run, the
//!   deepest word touched found, measured from the stack pointer at the
//!   call), and the whole run's (from the top of the stack: every frame);
//! - the instructions one law step and one whole sample (law, plant and
//!   reference RK4) cost, from SysTick under `-icount shift=0` (QEMU advances
//!   its virtual clock by 1 ns per instruction, and SysTick counts that clock
//!   at the core frequency), calibrated against a loop of known length.
//!
//! `cargo run --release --target thumbv7em-none-eabihf` (QEMU) or `cargo run --release` (host).
#![cfg_attr(target_os = "none", no_std, no_main)]

use asv_fixed_time_firmware::{line, replay::replay, replay_line, run};

/// 5 s of Section 5.3 at 50 Hz.
const SAMPLES: usize = 250;

#[cfg(not(target_os = "none"))]
fn main() -> std::process::ExitCode {
    let mut out = String::new();
    let result = run(SAMPLES, |k, tau, e| {
        // Writing to a String cannot fail.
        let _ = line(&mut out, k, tau, e);
    })
    .and_then(|()| {
        replay(|k, tau| {
            let _ = replay_line(&mut out, k, tau);
        })
    });
    print!("{out}");
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(target_os = "none")]
mod target {
    use super::*;
    use asv_fixed_time_firmware::Loop;
    use core::fmt::Write;
    use cortex_m::peripheral::{syst::SystClkSource, SYST};
    use cortex_m_rt::entry;
    use cortex_m_semihosting::{debug, hio};
    use panic_semihosting as _;

    const PAINT: u32 = 0xA5A5_A5A5;

    extern "C" {
        /// The end of .bss and .uninit (cortex-m-rt): the stack may grow down to here.
        static mut __sheap: u32;
        /// The initial stack pointer, the top of RAM (cortex-m-rt).
        static _stack_start: u32;
    }

    fn stack_pointer() -> usize {
        cortex_m::register::msp::read() as usize
    }

    /// Paints the free stack below the caller's frame.
    fn paint() {
        let bottom = core::ptr::addr_of_mut!(__sheap) as usize;
        let top = stack_pointer() - 256;
        let mut p = bottom;
        while p < top {
            // SAFETY: [bottom, top) is RAM below every live frame and above
            // all statics; nothing else uses it (no interrupts are enabled).
            unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
            p += 4;
        }
    }

    /// The lowest address written since [`paint`].
    fn deepest() -> usize {
        let mut p = core::ptr::addr_of_mut!(__sheap) as usize;
        // SAFETY: reading RAM between the statics and the stack pointer.
        while unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
            p += 4;
        }
        p
    }

    /// Ends the QEMU run with `code` (semihosting); on a board, waits.
    fn exit(code: debug::ExitStatus) -> ! {
        debug::exit(code);
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// SysTick ticks elapsed during `f` (a 24-bit down-counter).
    fn ticks(syst: &mut SYST, f: impl FnOnce()) -> u32 {
        syst.clear_current();
        let start = SYST::get_current();
        f();
        let end = SYST::get_current();
        start.wrapping_sub(end) & 0x00FF_FFFF
    }

    /// 2·n instructions: `subs` and `bne`, n times.
    fn known_loop(n: u32) {
        // SAFETY: a register countdown, no memory touched.
        unsafe {
            core::arch::asm!("1:", "subs {0}, #1", "bne 1b", inout(reg) n => _, options(nomem, nostack));
        }
    }

    #[entry]
    fn main() -> ! {
        let mut out = hio::hstdout().ok();
        let mut say = |s: &str| {
            if let Some(o) = out.as_mut() {
                let _ = o.write_str(s);
            }
        };
        let mut text: heapless_line::Line = heapless_line::Line::new();
        paint();
        let result = run(SAMPLES, |k, tau, e| {
            text.clear();
            let _ = line(&mut text, k, tau, e);
            say(text.as_str());
        });
        // From the top of the stack: main's own frame (which holds the loop)
        // included.
        let top = core::ptr::addr_of!(_stack_start) as usize;
        let run_depth = top - deepest();
        let result = result.and_then(|()| {
            replay(|k, tau| {
                text.clear();
                let _ = replay_line(&mut text, k, tau);
                say(text.as_str());
            })
        });
        if let Err(e) = result {
            text.clear();
            let _ = writeln!(text, "# error: {e}");
            say(text.as_str());
            exit(debug::EXIT_FAILURE)
        }

        // One law step's stack, from a loop a few samples in.
        let mut l = match Loop::section_5_3() {
            Ok(l) => l,
            Err(_) => exit(debug::EXIT_FAILURE),
        };
        for _ in 0..10 {
            let _ = l.sample();
        }
        paint();
        let sp = stack_pointer();
        let tau = l.law_step();
        let step_depth = sp - deepest();
        if let Ok(tau) = tau {
            l.advance(&tau);
        }

        // Instruction counts by SysTick.
        let Some(mut cp) = cortex_m::Peripherals::take() else {
            exit(debug::EXIT_FAILURE)
        };
        cp.SYST.set_clock_source(SystClkSource::Core);
        cp.SYST.set_reload(0x00FF_FFFF);
        cp.SYST.enable_counter();
        let calibration = ticks(&mut cp.SYST, || known_loop(1_000_000));
        let mut law_ticks = 0u32;
        let mut sample_ticks = 0u32;
        const MEASURED: u32 = 50;
        for _ in 0..MEASURED {
            let mut tau = None;
            law_ticks += ticks(&mut cp.SYST, || tau = l.law_step().ok());
            let tau = tau.unwrap_or_default();
            sample_ticks += advance_ticks(&mut cp.SYST, &mut l, &tau);
        }
        sample_ticks += law_ticks;
        let per_instruction = calibration as f32 / 2.0e6;
        text.clear();
        let _ = writeln!(
            text,
            "# stack: one law step {step_depth} B, the whole run {run_depth} B"
        );
        say(text.as_str());
        text.clear();
        let _ = writeln!(
            text,
            "# instructions: law step {:.0}, whole sample {:.0} (SysTick {} ticks per 2e6-instruction loop)",
            law_ticks as f32 / MEASURED as f32 / per_instruction,
            sample_ticks as f32 / MEASURED as f32 / per_instruction,
            calibration
        );
        say(text.as_str());
        exit(debug::EXIT_SUCCESS)
    }

    /// Ticks of advancing the plant and the reference over one period.
    fn advance_ticks(syst: &mut SYST, l: &mut Loop, tau: &nalgebra::Vector3<f32>) -> u32 {
        ticks(syst, || l.advance(tau))
    }

    /// A fixed-capacity line buffer (no allocator on the target).
    mod heapless_line {
        pub struct Line {
            buf: [u8; 160],
            len: usize,
        }
        impl Line {
            pub const fn new() -> Self {
                Self {
                    buf: [0; 160],
                    len: 0,
                }
            }
            pub fn clear(&mut self) {
                self.len = 0;
            }
            pub fn as_str(&self) -> &str {
                core::str::from_utf8(&self.buf[..self.len]).unwrap_or("")
            }
        }
        impl core::fmt::Write for Line {
            fn write_str(&mut self, s: &str) -> core::fmt::Result {
                let b = s.as_bytes();
                if self.len + b.len() > self.buf.len() {
                    return Err(core::fmt::Error);
                }
                self.buf[self.len..self.len + b.len()].copy_from_slice(b);
                self.len += b.len();
                Ok(())
            }
        }
    }
}
