"""Türkçe metinler: kitabın (Bingül & Küçük, Robot Dinamiği) kendi terimleriyle.

Dizgiler %-şablonlarıdır; %(i)s (eklem/bağ numarası), %(im1)s (i-1), %(k)s, %(j)s,
%(q)s (i. eklem değişkeninin LaTeX'i), %(axis)s, %(n)s, %(robot)s ... doldurulur.
Satır içi matematik $...$ arasında yazılır.
"""

CODE = "tr"
NAME = "Türkçe"

TITLE = "%(robot)s: dinamik model"
SUBTITLE = "%(method)s yöntemiyle adım adım"
INTRO = (
    "Bu raporda robot kolunun eklem uzayındaki dinamik modeli "
    "$\\tau = D(q)\\ddot{q} + C(q,\\dot{q}) + G(q) + b(\\dot{q})$, "
    "Bingül ve Küçük'ün Robot Dinamiği bölümündeki Lagrange-Euler yönteminin sırası ve "
    "gösterimiyle adım adım çıkarılmıştır: ileri yön kinematik matrisleri, her bağın kütle "
    "merkezi, atalet tensörü ve Jakobiyen matrisi, kütle matrisi, hız bağlaşım matrisleri, "
    "Coriolis ve merkezkaç kuvvet vektörü, yerçekimi vektörü ve tork ifadeleri. "
    "Kısaltmalar: $c\\theta_{1} = \\cos\\theta_{1}$, $s\\theta_{12} = \\sin(\\theta_{1}+\\theta_{2})$."
)
METHODS = {"lagrange": "Lagrange-Euler", "newton-euler": "Newton-Euler"}

SECTIONS = {
    "robot": "Robot",
    "kinematics": "Kinematik",
    "links": "Bağlar: kütle merkezi, atalet tensörü ve Jakobiyen matrisi",
    "mass": "Kütle matrisi",
    "coupling": "Hız bağlaşım matrisleri",
    "coriolis": "Coriolis ve merkezkaç kuvvet vektörü",
    "gravity": "Yerçekimi vektörü",
    "friction": "Sürtünme",
    "torque": "Tork ifadeleri",
    "steps": "Türetme adımları",
    "summary": "Özet",
}

SECTION_TEXT = {
    "links": "Her $i$ bağı için bağın kütle merkezi sanki uç işlevcisiymiş gibi kabul edilir: "
             "kütle merkezinin konumu $h_{i}$ ve Jakobiyen matrisi $J_{i}$, bağın kütle "
             "matrisine katkısını $m_{i} A_{i}^{T} A_{i} + B_{i}^{T} I_{i} B_{i}$ verir.",
    "coupling": "$i$. ekleme ait hız bağlaşım matrisinin elemanları "
                "$c^{i}_{kj} = \\frac{\\partial}{\\partial q_{k}} D_{ij} - "
                "\\frac{1}{2} \\frac{\\partial}{\\partial q_{i}} D_{kj}$ ile bulunur; "
                "$k$ satırı, $j$ sütunu gösterir.",
    "gravity": "$i$. eklemin yerçekimi terimi $G_{i} = -\\sum_{k} \\sum_{j=i}^{n} "
               "g_{k} m_{j} A^{j}_{ki}$ ifadesidir; x, y ve z eksenleri yönündeki terimler "
               "$X_{i}$, $Y_{i}$, $Z_{i}$ ile gösterilir.",
}

WORDS = {
    "revolute": "dönel",
    "prismatic": "prizmatik",
    "link_heading": "%(i)s. bağ (eklem değişkeni $%(q)s$, %(type)s eklem)",
    "summary_line": "%(name)s: %(n)s eklemli (%(kinds)s) robot kolu; koordinat sistemleri %(convention)s.",
    "dh_table": "Denavit-Hartenberg parametreleri",
    "convention_modified": "kitaptaki gibi değiştirilmiş (Craig) DH gösterimiyle yerleştirilmiştir",
    "convention_standard": "standart (klasik) DH gösterimiyle yerleştirilmiştir",
    "link_table": "Bağlar: kütle, kütle merkezi ve atalet tensörü",
    "col_joint": "Eklem $i$",
    "col_variable": "Değişken",
    "col_type": "Tip",
    "col_mass": "Kütle $m_{i}$",
    "col_com": "Kütle merkezi $\\Delta h_{i}$",
    "col_inertia": "Atalet tensörü $I_{mi}$",
    "col_friction": "Sürtünme",
    "gravity_vector": "Ana koordinat sistemine göre yerçekimi ivmesi vektörü:",
    "tool": "Uç işlevcisinin son bağ koordinat sistemine göre dönüşümü:",
    "values": "Robot dosyasındaki sayısal değerler (yalnızca sayısal hesapta kullanılır):",
    "others_zero": "Diğer elemanlar sıfırdır.",
    "all_zero": "Bütün elemanlar sıfırdır.",
    "d_elements": "Elemanları ($D_{ji} = D_{ij}$; yazılmayan elemanlar sıfırdır):",
    "velocity_products": "Her $c^{i}_{kj}$ elemanı $\\dot{q}_{k} \\dot{q}_{j}$ hız çarpımıyla "
                         "çarpılır; $c_{i}$ matrisi gibi düzenlenmiş hız çarpımları:",
    "coriolis_element": "%(i)s. eleman: karşılıklı elemanları çarpıp yan yana toplayalım.",
    "gravity_sum": "Eksen terimleri toplanarak:",
    "no_gravity": "Yerçekimi sıfır olduğundan $G(q) = 0$'dır.",
    "friction_none": "Robot dosyasında sürtünme ihmal edilmiştir; $b(\\dot{q}) = 0$.",
    "friction_law": "Viskoz ve Coulomb sürtünmesiyle "
                    "$b_{i} = b_{vi} \\dot{q}_{i} + f_{ci} \\operatorname{sign}(\\dot{q}_{i})$:",
    "armature": "Motor rotorlarının (armatür) ataletleri köşegene eklenir.",
    "matrix_form": "Matris biçiminde:",
    "summary_text": "Kapalı biçimdeki dinamik model:",
    "generated": "robodyn tarafından %(source)s dosyasından üretilmiştir.",
    # Türkçe ek: "ξ = 1'dir", "ξ = 0'dır"
    "xi_suffix_1": "'dir",
    "xi_suffix_0": "'dır",
}

# Kaydedilen her adım türü için bir başlık ve tek cümlelik bir açıklama.
KINDS = {
    "link_transform": {
        "heading": "İleri yön kinematik",
        "text": "İleri yön kinematik matrisleri ${}^{i-1}_{i}T$ aşağıdaki gibi bulunur:",
    },
    "base_transform": {
        "heading": "Ana koordinat sistemine göre dönüşüm",
        "text": "İlk $i$ ekleme ait homojen dönüşüm matrisi "
                "${}^{0}_{i}T = {}^{0}_{i-1}T \\; {}^{i-1}_{i}T$ çarpımıyla bulunur:",
    },
    "tool_transform": {
        "heading": "Uç işlevcisi",
        "text": "Uç işlevcisinin ana koordinat sistemine göre homojen dönüşüm matrisi:",
    },
    "com_local": {
        "heading": "Kütle merkezi",
        "text": "%(i)s. ekleme yerleştirilen koordinat sistemine göre %(i)s. bağın kütle "
                "merkezinin konumu aşağıdaki vektörle ifade edilir:",
    },
    "inertia_com": {
        "heading": "Kütle merkezine göre atalet tensörü",
        "text": "%(i)s. bağın kütle merkezine göre atalet tensörü:",
    },
    "inertia_base": {
        "heading": "Ana koordinat sistemine göre atalet tensörü",
        "text": "%(i)s. bağın ana koordinat sistemine göre atalet tensörü:",
    },
    "com_base": {
        "heading": "Kütle merkezinin ana koordinat sistemine göre konumu",
        "text": "Ana koordinat sistemine göre %(i)s. bağın kütle merkezinin koordinatları "
                "aşağıdaki gibi bulunur:",
    },
    "joint_axis": {
        "heading": "Eklem ekseni",
        "text": "$z^{%(i)s}$, %(i)s. eklemin koordinat sisteminin üçüncü kolon birim "
                "vektörüdür; eklem tip değişkeni $\\xi_{%(i)s} = %(xi)s$%(xi_sfx)s (%(type)s eklem: "
                "dönel eklemler için 1, prizmatik eklemler için 0 alınır).",
    },
    "jacobian": {
        "heading": "Jakobiyen matrisi",
        "text": "%(i)s. bağa ait Jakobiyen matrisi, $h_{%(i)s}$ vektörünün eklem "
                "değişkenlerine göre türevinin alınıp $z^{j}$ ve $\\xi_{j}$ değişkenlerinin "
                "kullanılmasıyla bulunur; $A_{%(i)s}$ doğrusal, $B_{%(i)s}$ açısal hızlardan "
                "kaynaklanan Jakobiyen alt matrisleridir:",
    },
    "mass_share": {
        "heading": "Kütle matrisine katkı",
        "text": "%(i)s. ekleme ait kütle matrisi, yani %(i)s. bağın manipülatörün genel atalet "
                "tensörüne katkısı aşağıdaki gibi elde edilir:",
    },
    "mass_matrix": {
        "heading": "Kütle matrisi",
        "text": "Kütle matrisi (manipülatör atalet tensörü), eklemlerin kütle matrislerinin "
                "toplanmasıyla bulunur; simetrik ve pozitif tanımlı bir matristir:",
    },
    "coupling": {
        "heading": "Hız bağlaşım elemanı",
        "text": "%(i)s. ekleme ait hız bağlaşım matrisinin $c^{%(i)s}_{%(k)s%(j)s}$ elemanı:",
    },
    "coupling_matrix": {
        "heading": "%(i)s. eklemin hız bağlaşım matrisi",
        "text": "%(i)s. ekleme ait hız bağlaşım matrisinin sıfır olmayan elemanları:",
    },
    "coriolis_vector": {
        "heading": "Coriolis ve merkezkaç kuvvet vektörü",
        "text": "Coriolis ve merkezkaç kuvvet vektörü, her bir ekleme ait hız bağlaşım "
                "matrisinin elemanlarının düzenlenmesiyle bulunur: "
                "$C_{i} = \\sum_{k=1}^{n} \\sum_{j=1}^{n} c^{i}_{kj} \\dot{q}_{k} \\dot{q}_{j}$.",
    },
    "coriolis_matrix": {
        "heading": "Coriolis matrisi",
        "text": "Kitapta yoktur, kontrol için eklenmiştir: aynı vektör Christoffel sembolleriyle "
                "$C(q,\\dot{q}) = N(q,\\dot{q}) \\dot{q}$ biçiminde yazılır, "
                "$N_{ij} = \\sum_{k} \\frac{1}{2} \\left( \\frac{\\partial D_{ij}}{\\partial q_{k}} + "
                "\\frac{\\partial D_{ik}}{\\partial q_{j}} - \\frac{\\partial D_{jk}}{\\partial q_{i}} "
                "\\right) \\dot{q}_{k}$; böylece $\\dot{D} - 2N$ ters simetriktir:",
    },
    "gravity_axis": {
        "heading": "%(i)s. eklem için yerçekimi vektörü, %(axis)s ekseni",
        "text": "%(i)s. eklem için yerçekimi ivmesi, yerçekiminin %(axis)s ekseni yönündeki "
                "bileşeninden:",
    },
    "gravity": {
        "heading": "Yerçekimi vektörü",
        "text": "Yerçekimi vektörü:",
    },
    "friction": {
        "heading": "Sürtünme",
        "text": "Sürtünme terimi, robot kolunun hareketine zıt olarak gerçekleşen sürtünmeyi "
                "temsil eder.",
    },
    "torque": {
        "heading": "Tork ifadeleri",
        "text": "Kütle matrisi, Coriolis ve merkezkaç kuvvet vektörü, yerçekimi vektörü ve "
                "sürtünmenin toplanmasıyla robotun her bir eyleyicisine etki eden tork ifadesi "
                "aşağıdaki gibi bulunur:",
    },
    # Newton-Euler: dışa doğru (ileri) yineleme, tabandan başlayarak bağ bağ
    "angular_velocity": {
        "heading": "Açısal hız",
        "text": "Dışa doğru (ileri) yineleme, %(i)s. bağ. %(i)s. bağın açısal hızı "
                "$\\omega_{%(i)s} = {}^{%(i)s}_{%(im1)s}R \\, \\omega_{%(im1)s} + "
                "\\xi_{%(i)s} %(qd)s \\hat{z}$ ($\\xi_{%(i)s} = %(xi)s$, "
                "$\\omega_{0} = 0$); %(i)s. bağla birlikte hareket eden ve z ekseni %(i)s. eklemin "
                "ekseni olan koordinat sisteminin eksenlerinde (değiştirilmiş DH gösteriminde "
                "%(i)s. koordinat sistemi) ifade edilmiştir:",
    },
    "angular_acceleration": {
        "heading": "Açısal ivme",
        "text": "%(i)s. bağın açısal ivmesi "
                "$\\dot{\\omega}_{%(i)s} = {}^{%(i)s}_{%(im1)s}R \\, \\dot{\\omega}_{%(im1)s} + "
                "\\xi_{%(i)s} \\left( {}^{%(i)s}_{%(im1)s}R \\, \\omega_{%(im1)s} \\times "
                "%(qd)s \\hat{z} + %(qdd)s \\hat{z} \\right)$:",
    },
    "linear_acceleration": {
        "heading": "Doğrusal ivme",
        "text": "Bu koordinat sisteminin merkezinin doğrusal ivmesi "
                "$\\dot{v}_{%(i)s} = {}^{%(i)s}_{%(im1)s}R \\left( \\dot{\\omega}_{%(im1)s} \\times "
                "p_{%(i)s} + \\omega_{%(im1)s} \\times (\\omega_{%(im1)s} \\times p_{%(i)s}) + "
                "\\dot{v}_{%(im1)s} \\right) + (1 - \\xi_{%(i)s}) \\left( 2 \\omega_{%(i)s} \\times "
                "%(qd)s \\hat{z} + %(qdd)s \\hat{z} \\right)$; burada $p_{%(i)s}$ "
                "merkezin bir önceki koordinat sistemine göre konumudur. Yerçekimi, ana koordinat "
                "sisteminin ivmesi $\\dot{v}_{0} = -g$ olarak hesaba katılır:",
    },
    "com_acceleration": {
        "heading": "Kütle merkezinin ivmesi",
        "text": "%(i)s. bağın kütle merkezinin ($p_{c%(i)s}$) doğrusal ivmesi "
                "$\\dot{v}_{c%(i)s} = \\dot{\\omega}_{%(i)s} \\times p_{c%(i)s} + \\omega_{%(i)s} "
                "\\times (\\omega_{%(i)s} \\times p_{c%(i)s}) + \\dot{v}_{%(i)s}$:",
    },
    "inertial_force": {
        "heading": "Atalet kuvveti",
        "text": "Newton denklemi: %(i)s. bağın kütle merkezine etkiyen atalet kuvveti "
                "$F_{%(i)s} = m_{%(i)s} \\dot{v}_{c%(i)s}$:",
    },
    "inertial_moment": {
        "heading": "Atalet momenti",
        "text": "Euler denklemi: %(i)s. bağın atalet momenti "
                "$N_{%(i)s} = I_{c%(i)s} \\dot{\\omega}_{%(i)s} + \\omega_{%(i)s} \\times "
                "I_{c%(i)s} \\omega_{%(i)s}$; kütle merkezine göre atalet tensörü aynı eksenlerde "
                "ifade edilir:",
    },
    # Newton-Euler: içe doğru (geri) yineleme, son bağdan tabana
    "force": {
        "heading": "Bağa etkiyen kuvvet",
        "text": "İçe doğru (geri) yineleme, %(i)s. bağ. %(im1)s. bağın %(i)s. bağa uyguladığı "
                "kuvvet, $f_{i} = {}^{i}_{i+1}R \\, f_{i+1} + F_{i}$ ($f_{n+1} = 0$) "
                "bağıntısından:",
    },
    "moment": {
        "heading": "Moment",
        "text": "%(im1)s. bağın %(i)s. bağa koordinat sisteminin merkezine göre uyguladığı "
                "moment, $n_{i} = N_{i} + {}^{i}_{i+1}R \\, n_{i+1} + p_{ci} \\times F_{i} + "
                "p_{i+1} \\times {}^{i}_{i+1}R \\, f_{i+1}$ ($n_{n+1} = 0$) bağıntısından; "
                "eklem torku bunun z bileşenidir: dönel eklem için "
                "$\\tau_{%(i)s} = n_{%(i)s}^{T} \\hat{z}$, prizmatik eklem için "
                "$f_{%(i)s}^{T} \\hat{z}$:",
    },
}

# -- yönteme özgü metinler -----------------------------------------------------------
# Newton-Euler raporunda INTRO, SECTION_TEXT ve KINDS girdilerinin yerini bunlar alır;
# ortak alt ifadelerle tutulan model ("recursive" yöntemi) INTRO_RECURSIVE'i kullanır.
_SHORT_FORMS = ("Kısaltmalar: $c\\theta_{1} = \\cos\\theta_{1}$, "
                "$s\\theta_{12} = \\sin(\\theta_{1}+\\theta_{2})$.")
INTRO_NE = (
    "Bu raporda robot kolunun eklem uzayındaki dinamik modeli "
    "$\\tau = D(q)\\ddot{q} + C(q,\\dot{q}) + G(q) + b(\\dot{q})$, "
    "Bingül ve Küçük'ün Robot Dinamiği bölümündeki gösterimle, yinelemeli Newton-Euler "
    "yöntemiyle adım adım çıkarılmıştır: ileri yön kinematik matrisleri; açısal hız ve "
    "ivmeleri ve doğrusal ivmeleri tabandan son bağa taşıyan ve her bağın atalet kuvvetini ve "
    "momentini veren dışa doğru (ileri) yineleme; kuvvet ve momentleri son bağdan tabana "
    "taşıyan ve eklem torklarını veren içe doğru (geri) yineleme; son olarak torklardan okunan "
    "kütle matrisi, Coriolis ve merkezkaç kuvvet vektörü ve yerçekimi vektörü. " + _SHORT_FORMS
)
INTRO_RECURSIVE = (
    "Bu raporda robot kolunun yinelemeli Newton-Euler yöntemiyle hesaplanan eklem uzayındaki "
    "dinamik modeli $\\tau = D(q)\\ddot{q} + C(q,\\dot{q}) + G(q) + b(\\dot{q})$ verilmiştir. "
    "Model açık olarak yazılamayacak kadar büyük olduğundan ortak alt ifadeler halinde "
    "tutulmuştur: sırayla hesaplanan ve adlandırılmış ara sonuçlar $x_{k}$; kütle matrisi, "
    "Coriolis ve merkezkaç kuvvet vektörü, yerçekimi vektörü ve tork ifadeleri bunlar "
    "cinsinden verilir. " + _SHORT_FORMS
)

SECTIONS.update({
    "outward": "Dışa doğru (ileri) yineleme",
    "inward": "İçe doğru (geri) yineleme",
    "subexpressions": "Ortak alt ifadeler",
})

SECTION_TEXT_NE = {
    "outward": "Tabandan son bağa doğru ($i = 1, \\dots, n$), duran tabandan başlanarak: "
               "$\\omega_{0} = \\dot{\\omega}_{0} = 0$, $\\dot{v}_{0} = -g$.",
    "inward": "Son bağdan tabana doğru ($i = n, \\dots, 1$), uç işlevcisine yük etkimediği "
              "kabul edilerek: $f_{n+1} = n_{n+1} = 0$.",
    "gravity": None,
}

KINDS_NE = {
    "mass_matrix": {
        "heading": "Kütle matrisi",
        "text": "Yinelemeden elde edilen eklem torkları $\\tau$ eklem ivmelerine göre "
                "doğrusaldır; kütle matrisi bunlardan $\\ddot{q}$'nun katsayıları olarak okunur "
                "($D_{ij}$, $\\tau_{i}$ içinde $\\ddot{q}_{j}$'yi çarpar). Kütle matrisi simetrik "
                "ve pozitif tanımlıdır:",
    },
    "coriolis_vector": {
        "heading": "Coriolis ve merkezkaç kuvvet vektörü",
        "text": "Coriolis ve merkezkaç kuvvet vektörü, $\\tau$'nun eklem hızlarını içeren "
                "terimlerinden, yani $\\dot{q}_{k} \\dot{q}_{j}$ hız çarpımlı terimlerden oluşur:",
    },
    "gravity": {
        "heading": "Yerçekimi vektörü",
        "text": "Yerçekimi vektörü $\\tau$'nun geri kalan kısmıdır; $\\dot{q} = 0$ ve "
                "$\\ddot{q} = 0$ için elde edilen torklardır:",
    },
    "subexpressions": {
        "heading": "Ortak alt ifadeler",
        "text": "Model %(count)s ortak alt ifade $x_{k}$ halinde tutulmuştur; JSON olarak "
                "dışa aktarılan ve kaynak koda dönüştürülen biçim budur: her biri eklem "
                "değişkenlerinden, parametrelerden ve kendinden önceki alt ifadelerden sırayla "
                "bir kez hesaplanır; aşağıdaki matrisler bunlar cinsinden yazılmıştır. "
                "İlk %(shown)s alt ifade:",
    },
}

WORDS.update({
    "closed_heading": "Kapalı biçimler",
    "closed_text": "Aynı model açılmış olarak (Newton-Euler, bütün terimler çarpılmış) ve "
                   "kitabın çarpım biçiminde. Okunamayacak kadar uzun elemanlar yazılmamıştır; "
                   "onlar için yukarıdaki özyinelemeli biçim kullanılmalıdır.",
    "closed_long": "%(names)s: kapalı biçimde okunamayacak kadar uzun (terim sayısı "
                   "parantez içinde); yukarıdaki özyinelemeli biçime bakınız.",
    "closed_none": "Açıldığında bu model okunamayacak kadar büyüktür (%(budget)s terimden "
                   "fazla); model yukarıdaki özyinelemeli biçimdir.",
    "subexpressions_more": "… ve %(rest)s alt ifade daha.",
})
