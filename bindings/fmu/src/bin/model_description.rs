//! Prints the FMU's `modelDescription.xml` (`build_fmu.py` packs it).
fn main() {
    print!(
        "{}",
        asv_fixed_time_fmu::model_description::model_description()
    );
}
