profile: perfect
