box: {mass_kg: 0.3}
