namespace gesturegen::retarget { const char* version() { return "0"; } }
