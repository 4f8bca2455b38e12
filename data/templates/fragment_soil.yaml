# Default fragment-soil clump templates (SPEC section 2, paper Fig. 2 "typical fragment soil
# particle models"). The paper does not give the geometries; these five clods are designed for
# seedbed: at scale 1 the primary sphere has a diameter of 10 mm and every element sphere lies
# within 6-15 mm (element size ratio 60-150 %). Every template is one connected body (each
# sphere overlaps another). Centres and radii in metres; the engine moves each template to its
# principal frame and scales it by a factor drawn from the size distribution.
#
# A user template file has the same format: a `templates` list of {name, spheres}.
templates:
  # A single rounded crumb: the primary sphere itself.
  - name: round
    spheres:
      - {center: [0.0, 0.0, 0.0], radius: 0.005}

  # An elongated, tapered clod: a large head (12 mm) fused to a smaller tail (8 mm) that sits
  # slightly off-axis; about 1.8 : 1 long.
  - name: elongated
    spheres:
      - {center: [-0.0035, 0.0, 0.0], radius: 0.006}
      - {center: [0.005, 0.0, 0.0005], radius: 0.004}

  # A bent clod: two arms of unequal length leave the primary sphere at an elbow of about 115
  # degrees, slightly out of plane.
  - name: bent
    spheres:
      - {center: [0.0, 0.0, 0.0], radius: 0.005}
      - {center: [0.0068, -0.0008, 0.0], radius: 0.0042}
      - {center: [-0.0032, 0.0058, 0.0006], radius: 0.0035}

  # A flat, plate-like clod: three lobes of decreasing size around the primary sphere, nearly in
  # one plane (trefoil); about twice as wide as it is thick.
  - name: flat
    spheres:
      - {center: [0.0, 0.0, 0.0], radius: 0.005}
      - {center: [0.0065, 0.0, 0.0003], radius: 0.0045}
      - {center: [-0.0033, 0.0057, -0.0004], radius: 0.004}
      - {center: [-0.003, -0.0055, 0.0002], radius: 0.0035}

  # A compact, knobbly clod: three lobes below the primary sphere in a tripod and a small knob
  # (6 mm) on top; roughly equant but with a rough surface.
  - name: compact
    spheres:
      - {center: [0.0, 0.0, 0.0], radius: 0.005}
      - {center: [0.004, 0.0, -0.0015], radius: 0.0045}
      - {center: [-0.002, 0.0035, -0.0015], radius: 0.004}
      - {center: [-0.002, -0.0035, -0.0015], radius: 0.004}
      - {center: [0.0, 0.0, 0.0045], radius: 0.003}
