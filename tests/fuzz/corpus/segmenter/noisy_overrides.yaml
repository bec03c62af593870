# A segmenter section: a base profile and overrides by Options name.
profile: noisy
edge_bias_px: -1.2
edge_noise_px: 1.5
fill_gaps_px: 2
false_blobs_per_kpx: {fitting: 2.0, tower: 0.1, background: 0.05}
latency_frames: 1
