// XML syntax error: an unclosed element.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/xml_syntax.urdf")]
pub struct Arm;

fn main() {}
