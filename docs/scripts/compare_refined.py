"""How a refined gait differs from the amplitude-only one: python compare_refined.py THEOREM1.json REFINED.json"""
import json, sys, numpy as np
t = json.load(open(sys.argv[1])); r = json.load(open(sys.argv[2]))
z0 = np.array([complex(i['re'], i['im']) for i in t['inputs']])
S = r['refinement']['amplitude_only_scale']
z1 = np.array([complex(i['re'], i['im']) for i in r['harmonics'][0]['inputs']])
za = S * z0
print("orders", [h['order'] for h in r['harmonics']], "S", S)
print("relative norm difference", np.linalg.norm(z1 - za) / np.linalg.norm(za))
print("rms amplitude change", np.linalg.norm(z1) / np.linalg.norm(za) - 1)
amax = abs(za).max()
print("largest amplitude change / largest amplitude", (abs(z1) - abs(za)).__abs__().max() / amax)
big = abs(za) > 0.1 * amax
d = np.angle(z1[big] / za[big], deg=True)
print("phase turn of actuators above a tenth of the peak: max", abs(d).max(), "deg, median", np.median(abs(d)))
for h in r['harmonics'][1:]:
    zh = np.array([complex(i['re'], i['im']) for i in h['inputs']])
    print("harmonic", h['order'], "norm / first", np.linalg.norm(zh) / np.linalg.norm(z1))
