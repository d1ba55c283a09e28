//! Prints an FMU's `modelDescription.xml` (`build_fmu.py` packs it):
//! `model-description controller` or `model-description vessel`.
use asv_fixed_time_fmu::slave::Kind;

fn main() -> std::process::ExitCode {
    let kind = match std::env::args().nth(1).as_deref() {
        Some("controller") => Kind::Controller,
        Some("vessel") => Kind::Vessel,
        other => {
            eprintln!("model-description: expected `controller` or `vessel`, got {other:?}");
            return std::process::ExitCode::from(2);
        }
    };
    print!(
        "{}",
        asv_fixed_time_fmu::model_description::model_description(kind)
    );
    std::process::ExitCode::SUCCESS
}
