%
O5001 (DENG 2006 CH. 5 POCKET, INCH)
(Thesis Section 5.2, Table 5.1: a pocket 3.5 x 4.5 x 2.5 in [88.9 x 114.3 x 63.5 mm])
(in the centre of the top face of the 5 x 6 x 3 in Al 6061 block, 25 levels of)
(0.1 in [2.54 mm]. Per level: plunge, 9 straight passes along X 0.4375 in apart,)
(then a contour pass along the walls whose three corners are arcs of 0.25 in)
(radius [G3 by I/J and by R]; 10 passes a level, 250 passes. The straight passes)
(are those of fixture-cell toolpath pocket --config deng2006_ch5.yaml --center 0,0)
(--size 0.0889,0.1143 --depth 0.0635 --level-depth 0.00254 --stepover 0.0127;)
(its contour turns square corners.)
(Program zero: top face centre = fixture [0, 0, 0.0381] m, operation.work_offset of)
(deng2006_ch5.yaml. Tool T2 of tools.yaml, 5,000 rpm, 20 in/min, plunge 10 in/min.)
(A comment starting with PASS starts a new pass [docs/gcode.md].)
G17 G20 G40 G49 G80 G90 G94 G91.1
T2 M6
S5000 M3
G54 G0 X-1.25 Y-1.75
G43 H2 Z0.2
(PASS 1: level 1, plunge and straight pass 1)
G1 Z-0.1 F10
G1 X1.25 F20
Y-1.3125
(PASS 2: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 3: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 4: straight pass 4)
G1 X-1.25
Y0
(PASS 5: straight pass 5)
G1 X1.25
Y0.4375
(PASS 6: straight pass 6)
G1 X-1.25
Y0.875
(PASS 7: straight pass 7)
G1 X1.25
Y1.3125
(PASS 8: straight pass 8)
G1 X-1.25
Y1.75
(PASS 9: straight pass 9)
G1 X1.25
(PASS 10: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 11: level 2, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.2 F10
G1 X1.25 F20
Y-1.3125
(PASS 12: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 13: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 14: straight pass 4)
G1 X-1.25
Y0
(PASS 15: straight pass 5)
G1 X1.25
Y0.4375
(PASS 16: straight pass 6)
G1 X-1.25
Y0.875
(PASS 17: straight pass 7)
G1 X1.25
Y1.3125
(PASS 18: straight pass 8)
G1 X-1.25
Y1.75
(PASS 19: straight pass 9)
G1 X1.25
(PASS 20: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 21: level 3, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.3 F10
G1 X1.25 F20
Y-1.3125
(PASS 22: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 23: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 24: straight pass 4)
G1 X-1.25
Y0
(PASS 25: straight pass 5)
G1 X1.25
Y0.4375
(PASS 26: straight pass 6)
G1 X-1.25
Y0.875
(PASS 27: straight pass 7)
G1 X1.25
Y1.3125
(PASS 28: straight pass 8)
G1 X-1.25
Y1.75
(PASS 29: straight pass 9)
G1 X1.25
(PASS 30: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 31: level 4, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.4 F10
G1 X1.25 F20
Y-1.3125
(PASS 32: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 33: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 34: straight pass 4)
G1 X-1.25
Y0
(PASS 35: straight pass 5)
G1 X1.25
Y0.4375
(PASS 36: straight pass 6)
G1 X-1.25
Y0.875
(PASS 37: straight pass 7)
G1 X1.25
Y1.3125
(PASS 38: straight pass 8)
G1 X-1.25
Y1.75
(PASS 39: straight pass 9)
G1 X1.25
(PASS 40: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 41: level 5, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.5 F10
G1 X1.25 F20
Y-1.3125
(PASS 42: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 43: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 44: straight pass 4)
G1 X-1.25
Y0
(PASS 45: straight pass 5)
G1 X1.25
Y0.4375
(PASS 46: straight pass 6)
G1 X-1.25
Y0.875
(PASS 47: straight pass 7)
G1 X1.25
Y1.3125
(PASS 48: straight pass 8)
G1 X-1.25
Y1.75
(PASS 49: straight pass 9)
G1 X1.25
(PASS 50: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 51: level 6, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.6 F10
G1 X1.25 F20
Y-1.3125
(PASS 52: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 53: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 54: straight pass 4)
G1 X-1.25
Y0
(PASS 55: straight pass 5)
G1 X1.25
Y0.4375
(PASS 56: straight pass 6)
G1 X-1.25
Y0.875
(PASS 57: straight pass 7)
G1 X1.25
Y1.3125
(PASS 58: straight pass 8)
G1 X-1.25
Y1.75
(PASS 59: straight pass 9)
G1 X1.25
(PASS 60: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 61: level 7, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.7 F10
G1 X1.25 F20
Y-1.3125
(PASS 62: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 63: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 64: straight pass 4)
G1 X-1.25
Y0
(PASS 65: straight pass 5)
G1 X1.25
Y0.4375
(PASS 66: straight pass 6)
G1 X-1.25
Y0.875
(PASS 67: straight pass 7)
G1 X1.25
Y1.3125
(PASS 68: straight pass 8)
G1 X-1.25
Y1.75
(PASS 69: straight pass 9)
G1 X1.25
(PASS 70: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 71: level 8, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.8 F10
G1 X1.25 F20
Y-1.3125
(PASS 72: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 73: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 74: straight pass 4)
G1 X-1.25
Y0
(PASS 75: straight pass 5)
G1 X1.25
Y0.4375
(PASS 76: straight pass 6)
G1 X-1.25
Y0.875
(PASS 77: straight pass 7)
G1 X1.25
Y1.3125
(PASS 78: straight pass 8)
G1 X-1.25
Y1.75
(PASS 79: straight pass 9)
G1 X1.25
(PASS 80: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 81: level 9, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-0.9 F10
G1 X1.25 F20
Y-1.3125
(PASS 82: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 83: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 84: straight pass 4)
G1 X-1.25
Y0
(PASS 85: straight pass 5)
G1 X1.25
Y0.4375
(PASS 86: straight pass 6)
G1 X-1.25
Y0.875
(PASS 87: straight pass 7)
G1 X1.25
Y1.3125
(PASS 88: straight pass 8)
G1 X-1.25
Y1.75
(PASS 89: straight pass 9)
G1 X1.25
(PASS 90: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 91: level 10, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1 F10
G1 X1.25 F20
Y-1.3125
(PASS 92: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 93: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 94: straight pass 4)
G1 X-1.25
Y0
(PASS 95: straight pass 5)
G1 X1.25
Y0.4375
(PASS 96: straight pass 6)
G1 X-1.25
Y0.875
(PASS 97: straight pass 7)
G1 X1.25
Y1.3125
(PASS 98: straight pass 8)
G1 X-1.25
Y1.75
(PASS 99: straight pass 9)
G1 X1.25
(PASS 100: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 101: level 11, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.1 F10
G1 X1.25 F20
Y-1.3125
(PASS 102: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 103: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 104: straight pass 4)
G1 X-1.25
Y0
(PASS 105: straight pass 5)
G1 X1.25
Y0.4375
(PASS 106: straight pass 6)
G1 X-1.25
Y0.875
(PASS 107: straight pass 7)
G1 X1.25
Y1.3125
(PASS 108: straight pass 8)
G1 X-1.25
Y1.75
(PASS 109: straight pass 9)
G1 X1.25
(PASS 110: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 111: level 12, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.2 F10
G1 X1.25 F20
Y-1.3125
(PASS 112: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 113: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 114: straight pass 4)
G1 X-1.25
Y0
(PASS 115: straight pass 5)
G1 X1.25
Y0.4375
(PASS 116: straight pass 6)
G1 X-1.25
Y0.875
(PASS 117: straight pass 7)
G1 X1.25
Y1.3125
(PASS 118: straight pass 8)
G1 X-1.25
Y1.75
(PASS 119: straight pass 9)
G1 X1.25
(PASS 120: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 121: level 13, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.3 F10
G1 X1.25 F20
Y-1.3125
(PASS 122: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 123: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 124: straight pass 4)
G1 X-1.25
Y0
(PASS 125: straight pass 5)
G1 X1.25
Y0.4375
(PASS 126: straight pass 6)
G1 X-1.25
Y0.875
(PASS 127: straight pass 7)
G1 X1.25
Y1.3125
(PASS 128: straight pass 8)
G1 X-1.25
Y1.75
(PASS 129: straight pass 9)
G1 X1.25
(PASS 130: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 131: level 14, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.4 F10
G1 X1.25 F20
Y-1.3125
(PASS 132: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 133: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 134: straight pass 4)
G1 X-1.25
Y0
(PASS 135: straight pass 5)
G1 X1.25
Y0.4375
(PASS 136: straight pass 6)
G1 X-1.25
Y0.875
(PASS 137: straight pass 7)
G1 X1.25
Y1.3125
(PASS 138: straight pass 8)
G1 X-1.25
Y1.75
(PASS 139: straight pass 9)
G1 X1.25
(PASS 140: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 141: level 15, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.5 F10
G1 X1.25 F20
Y-1.3125
(PASS 142: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 143: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 144: straight pass 4)
G1 X-1.25
Y0
(PASS 145: straight pass 5)
G1 X1.25
Y0.4375
(PASS 146: straight pass 6)
G1 X-1.25
Y0.875
(PASS 147: straight pass 7)
G1 X1.25
Y1.3125
(PASS 148: straight pass 8)
G1 X-1.25
Y1.75
(PASS 149: straight pass 9)
G1 X1.25
(PASS 150: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 151: level 16, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.6 F10
G1 X1.25 F20
Y-1.3125
(PASS 152: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 153: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 154: straight pass 4)
G1 X-1.25
Y0
(PASS 155: straight pass 5)
G1 X1.25
Y0.4375
(PASS 156: straight pass 6)
G1 X-1.25
Y0.875
(PASS 157: straight pass 7)
G1 X1.25
Y1.3125
(PASS 158: straight pass 8)
G1 X-1.25
Y1.75
(PASS 159: straight pass 9)
G1 X1.25
(PASS 160: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 161: level 17, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.7 F10
G1 X1.25 F20
Y-1.3125
(PASS 162: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 163: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 164: straight pass 4)
G1 X-1.25
Y0
(PASS 165: straight pass 5)
G1 X1.25
Y0.4375
(PASS 166: straight pass 6)
G1 X-1.25
Y0.875
(PASS 167: straight pass 7)
G1 X1.25
Y1.3125
(PASS 168: straight pass 8)
G1 X-1.25
Y1.75
(PASS 169: straight pass 9)
G1 X1.25
(PASS 170: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 171: level 18, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.8 F10
G1 X1.25 F20
Y-1.3125
(PASS 172: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 173: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 174: straight pass 4)
G1 X-1.25
Y0
(PASS 175: straight pass 5)
G1 X1.25
Y0.4375
(PASS 176: straight pass 6)
G1 X-1.25
Y0.875
(PASS 177: straight pass 7)
G1 X1.25
Y1.3125
(PASS 178: straight pass 8)
G1 X-1.25
Y1.75
(PASS 179: straight pass 9)
G1 X1.25
(PASS 180: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 181: level 19, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-1.9 F10
G1 X1.25 F20
Y-1.3125
(PASS 182: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 183: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 184: straight pass 4)
G1 X-1.25
Y0
(PASS 185: straight pass 5)
G1 X1.25
Y0.4375
(PASS 186: straight pass 6)
G1 X-1.25
Y0.875
(PASS 187: straight pass 7)
G1 X1.25
Y1.3125
(PASS 188: straight pass 8)
G1 X-1.25
Y1.75
(PASS 189: straight pass 9)
G1 X1.25
(PASS 190: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 191: level 20, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2 F10
G1 X1.25 F20
Y-1.3125
(PASS 192: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 193: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 194: straight pass 4)
G1 X-1.25
Y0
(PASS 195: straight pass 5)
G1 X1.25
Y0.4375
(PASS 196: straight pass 6)
G1 X-1.25
Y0.875
(PASS 197: straight pass 7)
G1 X1.25
Y1.3125
(PASS 198: straight pass 8)
G1 X-1.25
Y1.75
(PASS 199: straight pass 9)
G1 X1.25
(PASS 200: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 201: level 21, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2.1 F10
G1 X1.25 F20
Y-1.3125
(PASS 202: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 203: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 204: straight pass 4)
G1 X-1.25
Y0
(PASS 205: straight pass 5)
G1 X1.25
Y0.4375
(PASS 206: straight pass 6)
G1 X-1.25
Y0.875
(PASS 207: straight pass 7)
G1 X1.25
Y1.3125
(PASS 208: straight pass 8)
G1 X-1.25
Y1.75
(PASS 209: straight pass 9)
G1 X1.25
(PASS 210: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 211: level 22, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2.2 F10
G1 X1.25 F20
Y-1.3125
(PASS 212: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 213: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 214: straight pass 4)
G1 X-1.25
Y0
(PASS 215: straight pass 5)
G1 X1.25
Y0.4375
(PASS 216: straight pass 6)
G1 X-1.25
Y0.875
(PASS 217: straight pass 7)
G1 X1.25
Y1.3125
(PASS 218: straight pass 8)
G1 X-1.25
Y1.75
(PASS 219: straight pass 9)
G1 X1.25
(PASS 220: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 221: level 23, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2.3 F10
G1 X1.25 F20
Y-1.3125
(PASS 222: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 223: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 224: straight pass 4)
G1 X-1.25
Y0
(PASS 225: straight pass 5)
G1 X1.25
Y0.4375
(PASS 226: straight pass 6)
G1 X-1.25
Y0.875
(PASS 227: straight pass 7)
G1 X1.25
Y1.3125
(PASS 228: straight pass 8)
G1 X-1.25
Y1.75
(PASS 229: straight pass 9)
G1 X1.25
(PASS 230: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 231: level 24, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2.4 F10
G1 X1.25 F20
Y-1.3125
(PASS 232: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 233: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 234: straight pass 4)
G1 X-1.25
Y0
(PASS 235: straight pass 5)
G1 X1.25
Y0.4375
(PASS 236: straight pass 6)
G1 X-1.25
Y0.875
(PASS 237: straight pass 7)
G1 X1.25
Y1.3125
(PASS 238: straight pass 8)
G1 X-1.25
Y1.75
(PASS 239: straight pass 9)
G1 X1.25
(PASS 240: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
(PASS 241: level 25, plunge and straight pass 1)
G0 X-1.25 Y-1.75
G1 Z-2.5 F10
G1 X1.25 F20
Y-1.3125
(PASS 242: straight pass 2)
G1 X-1.25
Y-0.875
(PASS 243: straight pass 3)
G1 X1.25
Y-0.4375
(PASS 244: straight pass 4)
G1 X-1.25
Y0
(PASS 245: straight pass 5)
G1 X1.25
Y0.4375
(PASS 246: straight pass 6)
G1 X-1.25
Y0.875
(PASS 247: straight pass 7)
G1 X1.25
Y1.3125
(PASS 248: straight pass 8)
G1 X-1.25
Y1.75
(PASS 249: straight pass 9)
G1 X1.25
(PASS 250: contour)
G1 X-1
G3 X-1.25 Y1.5 I0 J-0.25
G1 Y-1.5
G3 X-1 Y-1.75 I0.25 J0
G1 X1
G3 X1.25 Y-1.5 R0.25
G1 Y1.75
G0 Z0.2
M5
M30
%
