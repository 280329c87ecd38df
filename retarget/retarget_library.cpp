// Anchors libgesture_retarget so the library exists before (and whatever) its other sources are.
namespace gesturegen::retarget {
const char* library_name() { return "gesture_retarget"; }
}  // namespace gesturegen::retarget
